// RunSeriesWriter writes the files and columns of docs/run-folder.md.
#include "rig/record/run_series.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "test_files.hpp"

namespace rig::record {
namespace {

std::vector<std::string> lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(RunSeriesWriter, WritesTheDocumentedColumns) {
  const auto run = testing::scratch_dir() / "run";
  {
    RunSeriesWriter w(run);
    w.shape("arena", {{-45, -30}, {45, -30}, {45, 30}}, true);
    w.pose(0.02, "mav1", BodyKind::mav, 1.0, -2.5, 3.0, 0.5);
    w.pose(0.02, "target1", BodyKind::target, 4.0, 5.0, 1.7, 0.0);
    w.heights(0.02, "mav1", 3.0, 3.5, 3.1, std::nan(""));
    w.mission_event(8.5, "mav1", "search");
  }
  const auto arena = lines(run / "series/arena.csv");
  ASSERT_EQ(arena.size(), 5u) << "header, 3 points, closing point";
  EXPECT_EQ(arena[0], "shape,x_m,y_m");
  EXPECT_EQ(arena[1], "arena,-45,-30");
  EXPECT_EQ(arena[4], arena[1]);
  EXPECT_EQ(
      lines(run / "series/trajectories.csv"),
      (std::vector<std::string>{"t_s,body,kind,p_x_m,p_y_m,p_z_m,yaw_rad",
                                "0.02,mav1,mav,1,-2.5,3,0.5", "0.02,target1,target,4,5,1.7,0"}));
  EXPECT_EQ(lines(run / "series/heights.csv"),
            (std::vector<std::string>{
                "t_s,body,true_height_m,baro_height_m,corrected_height_m,lidar_height_m",
                "0.02,mav1,3,3.5,3.1,"}));
  EXPECT_EQ(lines(run / "series/mission_events.csv"),
            (std::vector<std::string>{"t_s,body,state", "8.5,mav1,search"}));
}

}  // namespace
}  // namespace rig::record

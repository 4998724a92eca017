// scripts/plot_run.py on a synthetic figure-eight run folder written with
// RunSeriesWriter: both PNGs exist, are PNG files (signature, IHDR) with the
// documented pixel size; malformed rows and missing files are survived.
#include <gtest/gtest.h>

#include <fstream>

#include "node_reader.hpp"  // file_text
#include "subprocess.hpp"
#include "synthetic_figure_eight.hpp"
#include "test_files.hpp"

namespace rig::record {
namespace {

namespace fs = std::filesystem;

struct PngSize {
  std::uint32_t width = 0, height = 0;
};

// Width and height from the IHDR chunk, which the PNG spec puts first.
std::optional<PngSize> png_size(const fs::path& path) {
  const std::string b = testing::file_text(path);
  const std::string signature = "\x89PNG\r\n\x1a\n";
  if (b.size() < 24 || b.compare(0, 8, signature) != 0 || b.compare(12, 4, "IHDR") != 0) {
    return std::nullopt;
  }
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<std::uint8_t>(b[at + i]);
    return v;
  };
  return PngSize{be32(16), be32(20)};
}

testing::RunResult plot(const fs::path& folder) {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  const std::string script = std::string(source ? source : ".") + "/scripts/plot_run.py";
  return testing::run({"sh", "-c", "'" + script + "' '" + folder.string() + "' 2>&1"});
}

TEST(PlotRun, DrawsTopViewAndHeightsOfAFigureEightRun) {
  const auto folder = testing::scratch_dir() / "run";
  testing::write_synthetic_figure_eight(folder);
  const auto r = plot(folder);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto top = png_size(folder / "top_view.png");
  ASSERT_TRUE(top) << "top_view.png missing or not a PNG";
  EXPECT_EQ(top->width, 1000u);
  EXPECT_EQ(top->height, 750u);
  const auto height = png_size(folder / "height_mav1.png");
  ASSERT_TRUE(height) << "height_mav1.png missing or not a PNG";
  EXPECT_EQ(height->width, 1000u);
  EXPECT_EQ(height->height, 500u);
  EXPECT_GT(fs::file_size(folder / "top_view.png"), 20000u) << "a drawing, not an empty canvas";
  EXPECT_FALSE(fs::exists(folder / "height_target1.png")) << "only bodies with heights";
}

TEST(PlotRun, SkipsMalformedRowsAndSaysSo) {
  const auto folder = testing::scratch_dir() / "run";
  testing::write_synthetic_figure_eight(folder, 5.0);
  std::ofstream(folder / "series/trajectories.csv", std::ios::app)
      << "1.0,mav1,mav,not-a-number,0,0,0\n"
      << "1.0,mav1\n"
      << "\"unterminated\n";
  const auto r = plot(folder);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("skipped"), std::string::npos) << r.output;
  EXPECT_TRUE(png_size(folder / "top_view.png"));
}

TEST(PlotRun, EmptyRunFolderFailsCleanly) {
  const auto folder = testing::scratch_dir() / "empty";
  const auto r = plot(folder);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace rig::record

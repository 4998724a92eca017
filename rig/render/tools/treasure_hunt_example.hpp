#pragma once
// One Challenge 3 layout for people and benchmarks to look at (render_frame --scene
// treasure_hunt, bench_render's treasure hunt frames): what a picking MAV searching at
// `search_height_m` over `centre` sees in its 7.3 m x 4.4 m footprint (long side across
// its heading): 13 disks (three of them on moving bases), two orange objects, the drop
// box, the start zone's corner, two other MAVs 2 m below and above it with their shadows.
// The camera's own MAV adds its shadow (and a held disk) per pose.
#include <Eigen/Core>

#include "rig/render/treasure_hunt.hpp"

namespace rig::render::example {

inline void add_treasure_hunt_example(Scene& scene, GroundAppearance& ground,
                                      const TreasureHuntLook& look, const Eigen::Vector2d& centre,
                                      double search_height_m) {
  // The start zone's corner in view; the marking map is rebuilt with it.
  for (const Marking& m : start_zone_markings(look, centre + Eigen::Vector2d(-6.8, 7.5), 0.0)) {
    ground.markings.push_back(m);
  }
  ground.marking_map = MarkingMap(ground.markings, ground.marking_map.texel_m());
  const DiskColour colours[] = {DiskColour::red, DiskColour::green, DiskColour::blue,
                                DiskColour::yellow};
  const double disks[13][2] = {{-1.8, -3.6}, {0.9, -2.9}, {-0.4, -2.2}, {1.9, -1.5}, {-1.3, -0.9},
                               {0.4, -0.3},  {2.0, 0.4},  {-0.7, 0.9},  {1.1, 1.6},  {-1.9, 2.2},
                               {0.2, 2.8},   {1.6, 3.4},  {-0.9, 3.9}};
  for (int i = 0; i < 13; ++i) {
    const Eigen::Vector2d p = centre + Eigen::Vector2d(disks[i][0], disks[i][1]);
    if (i % 4 == 1) {
      add_treasure_disk_on_base(scene, look, colours[i % 4], p, 0.3 * i);
    } else {
      add_treasure_disk(scene, look, colours[i % 4], p);
    }
  }
  add_orange_object(scene, look, centre + Eigen::Vector2d(-1.0, -2.9), 1.2);
  add_orange_object(scene, look, centre + Eigen::Vector2d(1.0, -0.9), 0.2);
  add_treasure_drop_box(scene, look, centre + Eigen::Vector2d(1.3, 2.4), 0.1);
  add_other_mav(scene, look,
                Eigen::Vector3d(centre.x() + 0.5, centre.y() - 1.2, search_height_m - 2.0));
  add_other_mav(scene, look,
                Eigen::Vector3d(centre.x() + 1.5, centre.y() + 1.5, search_height_m + 2.0));
}

}  // namespace rig::render::example

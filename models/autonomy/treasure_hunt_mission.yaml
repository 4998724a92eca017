# The treasure hunt for one picking MAV (MBZIRC 2017 Challenge 3; paper Sec. 6.2,
# Fig. 10, Table 4). Read by autonomy::missions::TreasureHuntParams
# (autonomy/missions/treasure_hunt_mission.hpp). Field frame: origin at the arena's
# centre, x along its 90 m side (shared/spec/mbzirc2017.md). Positions of the zones
# are the rules' coarse positions as a team would configure them on site (assumed).
# Each parameter: value, unit, min, max, description (linted by tests/params).
arena:
  sector_min_world_m: {value: [-45.0, -30.0], unit: m, description: "south-west corner of the area this MAV explores (one MAV: the whole 90 m x 60 m arena)"}
  sector_max_world_m: {value: [45.0, 30.0], unit: m, description: north-east corner of that area}
  drop_zone_centre_world_m: {value: [0.0, -24.0], unit: m, description: "centre of the drop zone: the middle of the arena's south side, reachable from every sector (as models/arenas/c3_treasure_hunt.yaml; assumed)"}
  drop_zone_half_size_m: {value: 2.0, unit: m, min: 0.5, max: 20.0, description: "half side of the square drop zone (4 m x 4 m, as the arenas; assumed)"}
  start_zone_centre_world_m: {value: [-38.0, -23.0], unit: m, description: "centre of the 10 m start zone, where the MAV lands at the end (as models/arenas/c3_treasure_hunt.yaml; assumed). Not the take-off position: that is known only before the base station's corrections arrive"}
  wait_point_world_m: {value: [0.0, -18.0], unit: m, description: "where a MAV waits while the zone is occupied, and the side it leaves it by (outside the zone, towards the arena's middle)"}
flight:
  takeoff_height_m: {value: 1.5, unit: m, min: 0.3, max: 10.0, description: the take-off climbs vertically to this height before anything else}
  takeoff_climb_rate_m_s: {value: 1.5, unit: m/s, min: 0.1, max: 5.0, description: climb rate of the take-off}
  takeoff_abort_tilt_deg: {value: 20.0, unit: deg, min: 3.0, max: 80.0, description: "a tilt past this during the take-off (a dead motor or ESC) stops the motors"}
  takeoff_retry_s: {value: 1.0, unit: s, min: 0.1, max: 10.0, description: motors-on asked again after this long on the ground}
  exploration_height_m: {value: 4.0, unit: m, min: 1.0, max: 15.0, description: "height of the exploration (paper: 4 m)"}
  lane_spacing_m: {value: 5.0, unit: m, min: 0.5, max: 50.0, description: "distance between the spiral's lanes (the picking camera sees 5.5 m x 7.3 m at 4 m: a disk is seen whole on one lane at least)"}
  border_margin_m: {value: 2.5, unit: m, min: 0.0, max: 20.0, description: the spiral's outer loop this far inside the sector's border}
  waypoint_radius_m: {value: 1.0, unit: m, min: 0.1, max: 10.0, description: a waypoint is reached within this}
  exploration_seed: {value: 1, unit: "1", min: 0, max: 4611686018427387904, description: "seed of the spiral's random start after the first round (a scenario overrides it)"}
  max_exploration_rounds: {value: 3, unit: "1", min: 1, max: 1000, description: after this many rounds with nothing left to pick the MAV goes home}
  regain_control_interval_s: {value: 1.0, unit: s, min: 0.1, max: 60.0, description: control authority lost in flight is asked for again this often}
  return_battery_fraction: {value: 0.15, unit: "1", min: 0.0, max: 1.0, description: "below this battery charge the MAV flies home and lands (from the arena's far corner home is 10 s and the landing 15 s, under 3 % of the TB47D; a hunt at 0.2 landed after 14:20 with 80 % spent)"}
  home_arrival_radius_m: {value: 1.0, unit: m, min: 0.1, max: 10.0, description: home reached within this}
picking:
  confirm_radius_m: {value: 0.6, unit: m, min: 0.05, max: 5.0, description: over the object within this the colour is confirmed and tracking starts}
  confirm_max_speed_m_s: {value: 0.5, unit: m/s, min: 0.01, max: 10.0, description: "and moving slower than this relative to it (the approach at full speed passes over it first)"}
  confirm_timeout_s: {value: 2.0, unit: s, min: 0.1, max: 60.0, description: no tracked sighting for this long above the object is a failed pick}
  cone_r2_m: {value: 0.48, unit: m, min: 0.01, max: 5.0, description: "allowed horizontal error above h2 (paper: 0.48 m)"}
  cone_h2_m: {value: 0.8, unit: m, min: 0.02, max: 10.0, description: "the cone narrows below this magnet height above the disk (paper: 0.8 m)"}
  cone_h1_m: {value: 0.4, unit: m, min: 0.0, max: 10.0, description: "and is a cylinder below this (paper: 0.4 m)"}
  disk_radius_m: {value: 0.1, unit: m, min: 0.01, max: 1.0, description: radius r of a disk (rules)}
  cone_r1_fraction: {value: 0.8, unit: "1", min: 0.05, max: 1.0, description: "r1 = this times r (paper: a 20 % margin)"}
  sink_timeout_s: {value: 12.0, unit: s, min: 0.5, max: 120.0, description: "the alignment not reached for this long aborts the pick (paper: several seconds)"}
  sink_fast_above_m: {value: 1.5, unit: m, min: 0.0, max: 20.0, description: "while the magnet is higher than this over the disk the descent uses the normal mode's climb limit (1 m/s), below it the picking mode's (0.5 m/s, Table 4): the slow part is where the cone is narrow and the contact comes; 0 keeps the picking limit throughout (assumed)"}
  sink_max_speed_m_s: {value: 0.15, unit: m/s, min: 0.01, max: 10.0, description: "where the cone narrows (below h2) the MAV descends only while also moving slower than this relative to the disk: swinging through the cone at 0.25 m/s it meets the sand beside the disk before the next frame says so (seen in flight: contacts 0.2 m off the disk's centre)"}
  lost_timeout_s: {value: 4.0, unit: s, min: 0.05, max: 30.0, description: "the disk unseen this long during the descent aborts the pick (with the climb to see it again in between)"}
  reacquire_after_s: {value: 0.3, unit: s, min: 0.02, max: 30.0, description: "the disk unseen this long below reacquire_height_m: the MAV climbs back over where it was last seen (in flight the MAV drifted 0.3 m off the disk at 0.5-0.7 m, where the view is 0.7 m across and the disk out of it; the pick failed as lost)"}
  servo_max_age_s: {value: 0.5, unit: s, min: 0.0, max: 10.0, description: "the descent steers on the disk's offset from the MAV as the images measure it (visual servoing, autonomy/missions/relative_servo.hpp) while an image of it is at most this old; older, on the disk's field position. The field position carries the MAV's position estimate, whose GNSS part moves 0.1-0.3 m from one 5 Hz epoch to the next: servoing on it, the MAV wandered 0.3 m around the disk at 0.5-0.9 m for 20-40 s (third round, arena 2)"}
  servo_position_gain: {value: 0.5, unit: "1", min: 0.0, max: 1.0, description: "share of each image's innovation (measured minus predicted offset at its exposure) taken into the offset (assumed; tests/closed_loop)"}
  servo_bias_gain_1_s: {value: 2.0, unit: 1/s, min: 0.0, max: 100.0, description: "rate at which the estimate of the flight controller's velocity error follows the error the images imply (an image's innovation over the time since the previous image), a first-order filter over that time and never more than all of it. The N1's velocity errs by about 0.1 m/s for seconds, and the MPC flies the estimated velocity to the target's (tests/closed_loop: at 10 images/s, 0.1 m/s error for 2 s held 0.138 m at most without, rms 0.047 m with 2). As a fixed gain per image, the box search's images (only level and slow, seconds apart) kicked the estimate to its clip and put releases 1.6 m off the box (fourth round, arena 2)"}
  servo_max_bias_m_s: {value: 0.4, unit: m/s, min: 0.0, max: 5.0, description: the velocity error estimate is clipped to this (twice DJI's 0.2 m/s)}
  reacquire_height_m: {value: 1.5, unit: m, min: 0.3, max: 10.0, description: "the height (laser-corrected body) of that climb: the view is 2 m across there"}
  magnet_depth_m: {value: 0.39, unit: m, min: 0.0, max: 2.0, description: "the magnet's face below the body origin (models/vehicles/picking_payload.yaml's gripper, hanging)"}
  disk_top_m: {value: 0.02, unit: m, min: 0.0, max: 1.0, description: a disk's top above the ground (rules' disk thickness, assumed)}
  safety_height_m: {value: 0.36, unit: m, min: 0.05, max: 5.0, description: "the descent stops when the laser-corrected body height falls below this (a rod switch stuck open): just below the height where the magnet meets a disk (0.41 m)"}
  lift_check_height_m: {value: 1.5, unit: m, min: 0.3, max: 10.0, description: the attached-object check starts this high after the pick}
  attached_check_s: {value: 1.5, unit: s, min: 0.1, max: 30.0, description: attached-object answers gathered this long}
  attached_fraction: {value: 0.6, unit: "1", min: 0.0, max: 1.0, description: at least this share of them must say attached for a pick}
  drop_detect_s: {value: 1.5, unit: s, min: 0.1, max: 60.0, description: "while carrying, no answer saying attached for this long means the disk fell (a weak magnet)"}
delivery:
  transfer_height_m: {value: 8.0, unit: m, min: 1.0, max: 19.0, description: "carry to and enter the drop zone at this height (paper: 8 m)"}
  box_search_radius_m: {value: 1.5, unit: m, min: 0.0, max: 20.0, description: half side of the square searched for the box around the zone's centre}
  box_search_timeout_s: {value: 15.0, unit: s, min: 1.0, max: 600.0, description: "the box not found in this long: release over the zone's centre (paper: 15 s)"}
  box_search_dwell_s: {value: 2.0, unit: s, min: 0.0, max: 60.0, description: "the MAV is held level and slow this long at each search point (the zone's centre first) before the next: only such frames count as box detections"}
  box_confirmations: {value: 3, unit: "1", min: 1, max: 1000, description: box detections before descending to it}
  drop_height_above_rim_m: {value: 1.0, unit: m, min: 0.2, max: 10.0, description: "release this high above the box's rim, or above the ground without the box (paper: 1 m)"}
  box_rim_height_m: {value: 0.3, unit: m, min: 0.0, max: 3.0, description: "the box's walls (models/autonomy/drop_box.yaml's rim)"}
  drop_align_m: {value: 0.25, unit: m, min: 0.01, max: 5.0, description: released when the body is this close over the target horizontally (the box is 1 m)}
  release_max_speed_m_s: {value: 0.3, unit: m/s, min: 0.01, max: 10.0, description: "and moving slower than this: a disk released while the MAV moves keeps its speed (0.35 s of fall from 1 m)"}
  box_max_tilt_deg: {value: 5.0, unit: deg, min: 0.1, max: 45.0, description: "box detections count only while the body is this level (while tilting, the attitude's timing error at the frame moves the box: 1 deg at 8 m is 14 cm)"}
  box_max_speed_m_s: {value: 1.0, unit: m/s, min: 0.01, max: 20.0, description: and while the MAV is this slow}
  box_servo_gain: {value: 0.3, unit: "1", min: 0.0, max: 1.0, description: "over the box, each new detection moves the target by this fraction of its difference (visual servoing: the GNSS error changes between the search at 8 m and the release)"}
  box_servo_max_age_s: {value: 4.0, unit: s, min: 0.0, max: 30.0, description: "over the box the descent steers on the box's offset from the MAV (the descent's servo, with its velocity error estimate from the search's images) for this long after the last image: the detector finds the box down to about 2 m (c3_perception_evaluation --box-only --camera-scale 0.5: 19 of 19 from 3 m, 10 of 12 from 2 m, 0 of 2 from 1.6 m), the release is at 1.6 m. The box's field position carries the GNSS drift since it was seen: releases 0.2-1.1 m off the box's centre (a 1 m box) in the fourth round's arena 2"}
  release_s: {value: 1.0, unit: s, min: 0.0, max: 30.0, description: the magnet is off this long before the MAV leaves}
  drop_zone_ignore_margin_m: {value: 1.0, unit: m, min: 0.0, max: 20.0, description: "disks seen inside the drop zone or this close around it are not picked: they were delivered, or fell on the way in"}
  wait_timeout_s: {value: 60.0, unit: s, min: 1.0, max: 1200.0, description: "waiting in front of an occupied zone this long: safe delivery just inside its border"}
  safe_delivery_inset_m: {value: 0.5, unit: m, min: 0.0, max: 10.0, description: the safe delivery releases this far inside the zone's border}
objects:
  association_radius_m: {value: 1.0, unit: m, min: 0.05, max: 20.0, description: a detection this close to a known object of its colour is that object}
  max_object_speed_m_s: {value: 1.5, unit: m/s, min: 0.0, max: 20.0, description: "the association radius grows by this speed times the time the object was not seen (the rules' moving bases: at most 5 km/h): a disk on a moving base seen again before its motion is known is still the same object (in flight one was added anew five times, 2 m on each time, and each copy was hovered over and not confirmed)"}
  association_growth_s: {value: 2.0, unit: s, min: 0.0, max: 60.0, description: "for at most this long (a radius of 4 m), so that a stale object does not swallow another disk of its colour"}
  velocity_window_s: {value: 2.0, unit: s, min: 0.1, max: 60.0, description: sightings this recent give an object's velocity}
  moving_speed_m_s: {value: 0.15, unit: m/s, min: 0.0, max: 10.0, description: faster than this an object is moving and is intercepted with its velocity}
  stale_after_s: {value: 120.0, unit: s, min: 1.0, max: 3600.0, description: objects not seen for this long are chosen after all fresher ones}
  max_attempts: {value: 2, unit: "1", min: 1, max: 100, description: "failed picks before an object is skipped (issue: retried once)"}
  retry_skipped_after_s: {value: 60.0, unit: s, min: 1.0, max: 3600.0, description: "a skipped object seen again this long after it was skipped is tried once more, the wait doubling with each skip (arena 1 of the third round: the last five disks, a moving one not confirmed and skipped for good among them, were flown over within 1.4 m for 356 s and never tried again)"}

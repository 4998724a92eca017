# Challenge 3 object perception (paper Sec. 4.2): coloured disks and orange
# objects in the picking MAV's colour camera. Read by autonomy_perception
# (load_object_perception_config). The colour prototypes are trained on site
# with `train_colours` (docs/colour-training.md) and live in their own file.
# Each parameter: value, unit, min, max, description (linted by tests/params).

colour_prototypes: colour_prototypes

detector:
  target_object_px: {value: 30, unit: px, min: 4, max: 1000, description: "the image is scaled so an object's shorter side spans about this many pixels (paper: 30), never up"}
  max_tilt_deg: {value: 35, unit: deg, min: 0, max: 89, description: frames taken with the body tilted more than this are not searched}
  min_height_m: {value: 0.25, unit: m, min: 0.01, max: 100, description: below this camera height above the ground nothing is searched}
  seed_likelihood: {value: 0.4, unit: "1", min: 0, max: 1, description: "likelihood at which a colour counts as present; MSER runs only around such pixels (half of it on a quarter-size copy)"}
  roi_margin_px: {value: 10, unit: px, min: 0, max: 1000, description: margin around a colour's pixels given to MSER}
  coarse_search_above_px: {value: 1200000, unit: px, min: 0, max: 1000000000, description: "a bird's-eye image larger than this (up high, s near 1) is searched coarse to fine: colours found on an image at coarse_scale_ratio times s, only windows around them transformed at s"}
  coarse_scale_ratio: {value: 0.5, unit: "1", min: 0.1, max: 1, description: scale of the coarse search image over s}
  mser_delta: {value: 8, unit: "1", min: 1, max: 255, description: "MSER delta on the likelihood image (likelihood bytes)"}
  mser_max_variation: {value: 0.5, unit: "1", min: 0.01, max: 10, description: MSER maximum relative area variation}
  min_mean_likelihood: {value: 0.5, unit: "1", min: 0, max: 1, description: least mean colour likelihood inside a blob}
  min_contrast: {value: 0.35, unit: "1", min: 0, max: 1, description: least mean likelihood inside minus mean on the surrounding circle}
  contrast_circle_scale: {value: 1.6, unit: "1", min: 1, max: 10, description: radius of the background circle over the blob's equivalent radius}
  contrast_circle_samples: {value: 32, unit: "1", min: 4, max: 1024, description: points sampled on the background circle}
  duplicate_distance_ratio: {value: 0.5, unit: "1", min: 0, max: 10, description: blobs of one colour closer than this times the object width are one object}
  shape_free_height_m: {value: 0.9, unit: m, min: 0, max: 100, description: "below this camera height shapes are not tested (the object is partly in view)"}
  track_window_m: {value: 0.8, unit: m, min: 0.05, max: 100, description: half side of the tracking window on the object plane}
  track_max_misses: {value: 5, unit: frames, min: 0, max: 1000, description: frames without the tracked object before the whole image is searched again}
  attached_scale: {value: 0.125, unit: "1", min: 0.01, max: 1, description: the attached-object check works on the source image reduced by this}
  attached_min_area_fraction: {value: 0.06, unit: "1", min: 0, max: 1, description: "a blob of the picked colour covering this share of the image means a disk hangs from the gripper (held disks cover 0.09-0.16 in the rendered test frames: swung, tilted, cut by the image's edge)"}
  attached_likelihood: {value: 0.1, unit: "1", min: 0, max: 1, description: "likelihood of a pixel counted in the attached-object blob: low, because the held disk under the MAV sits in its shadow and the camera's white balance and exposure drift over a hunt (at 0.5 a held yellow disk was missed in half the frames with the walk at its bound; 0.05 took a bare view for one; tests/perception_on_render/attached_check_test.cpp)"}
  attached_disk_body_m: {value: [0.0, 0.0, 0.39], unit: m, description: "where a held disk's top centre hangs in the body frame (FRD): the magnet's face at the extended rod (models/vehicles/picking_payload.yaml, models/devices/gripper.yaml)"}
  attached_max_offset_m: {value: 0.12, unit: m, min: 0, max: 10, description: "the blob counts only if its centroid lies this close to there (the magnet swings a few centimetres on its ball joint; the image's bottom edge cuts the disk, which moves the visible part's centroid up to 4 cm): a large patch of the colour on the sand below is not a held disk (at likelihood 0.1 a green patch seen from 6 m was, and a disk that had fallen went unnoticed)"}

disk:
  length_m: {value: 0.2, unit: m, min: 0.01, max: 10, description: disk diameter (rules)}
  width_m: {value: 0.2, unit: m, min: 0.01, max: 10, description: disk diameter (rules)}
  top_height_m: {value: 0.02, unit: m, min: 0, max: 2, description: disk top above the ground (models/arenas/treasure_hunt_disks.yaml thickness)}
  min_area_ratio: {value: 0.45, unit: "1", min: 0, max: 1, description: least blob area over the disk's area}
  max_area_ratio: {value: 1.8, unit: "1", min: 1, max: 100, description: largest blob area over the disk's area}
  min_aspect: {value: 1.0, unit: "1", min: 1, max: 100, description: least long over short side of the oriented box}
  max_aspect: {value: 1.6, unit: "1", min: 1, max: 100, description: largest long over short side (a disk seen at its scale)}
  min_convexity: {value: 0.8, unit: "1", min: 0, max: 1, description: least pixels over convex hull area}

orange_object:
  length_m: {value: 2.0, unit: m, min: 0.01, max: 10, description: object length (rules)}
  width_m: {value: 0.2, unit: m, min: 0.01, max: 10, description: object width (rules)}
  top_height_m: {value: 0.05, unit: m, min: 0, max: 2, description: object top above the ground (assumed)}
  min_area_ratio: {value: 0.4, unit: "1", min: 0, max: 1, description: least blob area over the object's area}
  max_area_ratio: {value: 1.8, unit: "1", min: 1, max: 100, description: largest blob area over the object's area}
  min_aspect: {value: 5.0, unit: "1", min: 1, max: 100, description: least long over short side}
  max_aspect: {value: 16.0, unit: "1", min: 1, max: 100, description: largest long over short side}
  min_convexity: {value: 0.75, unit: "1", min: 0, max: 1, description: least pixels over convex hull area}

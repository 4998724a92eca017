# How the arena looks to the cameras (rig/render): sand, light and painted
# markings. The geometry of record for the track is models/arenas/mbzirc2017.yaml;
# the lines here are paint, drawn where the paper's photos show white lines and
# coloured markings (figure-eight track: circles of 20 m radius, centres 55 m apart).
# Field frame: origin at the arena centre, x along the 90 m side, z up.
sand:
  texel_m: {value: 0.01, unit: m, min: 0.001, max: 1.0, description: sand texel size}
  tile_texels: {value: 1024, unit: texel, min: 64, max: 4096, description: the sand texture repeats every tile (power of two; 1024 at 1 cm is a 10.24 m period)}
  albedo: {value: [0.76, 0.63, 0.46], unit: "1", description: mean sand albedo (red, green, blue)}
  grain_contrast: {value: 0.12, unit: "1", min: 0.0, max: 1.0, description: relative standard deviation of per-texel grain}
  ripple_contrast: {value: 0.03, unit: "1", min: 0.0, max: 1.0, description: relative amplitude of wind ripples and blotches}
  ripple_period_m: {value: 0.5, unit: m, min: 0.01, max: 100.0, description: wavelength of the wind ripples}
  glint_fraction: {value: 0.004, unit: "1", min: 0.0, max: 0.5, description: fraction of texels that are mirror-like quartz facets}
  glint_cone_deg: {value: 4.0, unit: deg, min: 0.01, max: 45.0, description: half angle of the reflection cone of a facet}
  glint_tilt_deg: {value: 15.0, unit: deg, min: 0.0, max: 60.0, description: facet normals tilt up to this from vertical}
  glint_radiance: {value: 4.0, unit: "1", min: 0.0, max: 100.0, description: radiance of a glint relative to white paper in sun (saturates the sensor)}
  seed: {value: 2017, unit: "1", min: 0, max: 4503599627370496, description: seed of the procedural texture}
lighting:
  sun_azimuth_deg: {value: 35.0, unit: deg, min: -360, max: 360, description: sun azimuth counter-clockwise from field +x}
  sun_elevation_deg: {value: 60.0, unit: deg, min: 1, max: 90, description: sun elevation}
  ambient: {value: 0.35, unit: "1", min: 0.0, max: 2.0, description: sky light on a horizontal surface relative to white paper in sun}
  sun: {value: 0.65, unit: "1", min: 0.0, max: 2.0, description: direct sun on a surface facing it, relative}
  sky: {value: [0.85, 0.9, 1.0], unit: "1", description: sky radiance relative to white paper in sun (red, green, blue)}
  max_ground_range_m: {value: 400.0, unit: m, min: 1.0, max: 100000.0, description: beyond this distance the ground is drawn as haze}
markings:
  texel_m: {value: 0.02, unit: m, min: 0.001, max: 1.0, description: resolution of the rasterised paint}
  items:
    # Arena boundary, 90 m x 60 m.
    - {kind: segment, from_m: {value: [-45, -30], unit: m, description: start}, to_m: {value: [45, -30], unit: m, description: end}, width_m: {value: 0.1, unit: m, min: 0, max: 100, description: line width}, colour: {value: [0.95, 0.95, 0.95], unit: "1", description: white paint}}
    - {kind: segment, from_m: {value: [45, -30], unit: m, description: start}, to_m: {value: [45, 30], unit: m, description: end}, width_m: {value: 0.1, unit: m, min: 0, max: 100, description: line width}, colour: {value: [0.95, 0.95, 0.95], unit: "1", description: white paint}}
    - {kind: segment, from_m: {value: [45, 30], unit: m, description: start}, to_m: {value: [-45, 30], unit: m, description: end}, width_m: {value: 0.1, unit: m, min: 0, max: 100, description: line width}, colour: {value: [0.95, 0.95, 0.95], unit: "1", description: white paint}}
    - {kind: segment, from_m: {value: [-45, 30], unit: m, description: start}, to_m: {value: [-45, -30], unit: m, description: end}, width_m: {value: 0.1, unit: m, min: 0, max: 100, description: line width}, colour: {value: [0.95, 0.95, 0.95], unit: "1", description: white paint}}
    # Figure-eight track: outer arcs of the two circles and the two crossing tangents.
    - {kind: arc, centre_m: {value: [27.5, 0], unit: m, description: circle centre}, radius_m: {value: 20, unit: m, min: 0, max: 1000, description: track radius}, start_deg: {value: -136.66, unit: deg, min: -360, max: 360, description: arc start}, end_deg: {value: 136.66, unit: deg, min: -360, max: 720, description: arc end}, width_m: {value: 0.15, unit: m, min: 0, max: 100, description: line width}, colour: {value: [0.95, 0.95, 0.95], unit: "1", description: white paint}}
    - {kind: arc, centre_m: {value: [-27.5, 0], unit: m, description: circle centre}, radius_m: {value: 20, unit: m, min: 0, max: 1000, description: track radius}, start_deg: {value: 43.34, unit: deg, min: -360, max: 360, description: arc start}, end_deg: {value: 316.66, unit: deg, min: -360, max: 720, description: arc end}, width_m: {value: 0.15, unit: m, min: 0, max: 100, description: line width}, colour: {value: [0.95, 0.95, 0.95], unit: "1", description: white paint}}
    - {kind: segment, from_m: {value: [-12.955, -13.727], unit: m, description: tangent point}, to_m: {value: [12.955, 13.727], unit: m, description: tangent point}, width_m: {value: 0.15, unit: m, min: 0, max: 100, description: line width}, colour: {value: [0.95, 0.95, 0.95], unit: "1", description: white paint}}
    - {kind: segment, from_m: {value: [-12.955, 13.727], unit: m, description: tangent point}, to_m: {value: [12.955, -13.727], unit: m, description: tangent point}, width_m: {value: 0.15, unit: m, min: 0, max: 100, description: line width}, colour: {value: [0.95, 0.95, 0.95], unit: "1", description: white paint}}
    # Centre line and coloured zone markings (red start zone, blue drop zone border).
    - {kind: segment, from_m: {value: [0, -30], unit: m, description: start}, to_m: {value: [0, 30], unit: m, description: end}, width_m: {value: 0.1, unit: m, min: 0, max: 100, description: line width}, colour: {value: [0.95, 0.95, 0.95], unit: "1", description: white paint}}
    - {kind: rectangle, centre_m: {value: [-38, -23], unit: m, description: centre}, size_m: {value: [10, 0.3], unit: m, description: length and width}, yaw_deg: {value: 0, unit: deg, min: -360, max: 360, description: rotation}, width_m: {value: 0.3, unit: m, min: 0, max: 100, description: nominal width}, colour: {value: [0.8, 0.15, 0.12], unit: "1", description: red paint}}
    - {kind: rectangle, centre_m: {value: [38, 23], unit: m, description: centre}, size_m: {value: [6, 0.3], unit: m, description: length and width}, yaw_deg: {value: 90, unit: deg, min: -360, max: 360, description: rotation}, width_m: {value: 0.3, unit: m, min: 0, max: 100, description: nominal width}, colour: {value: [0.1, 0.3, 0.75], unit: "1", description: blue paint}}

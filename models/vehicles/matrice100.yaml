# DJI Matrice 100 airframe (facts: shared/spec/devices.md).
# Each parameter: value, unit, min, max, description (linted by tests/params).
airframe:
  mass_kg: {value: 2.355, unit: kg, min: 0.5, max: 3.6, description: take-off mass with one TB47D battery (airframe 1755 g + battery 600 g)}
  max_takeoff_mass_kg: {value: 3.6, unit: kg, min: 1.0, max: 5.0, description: maximum take-off mass}
  wheelbase_m: {value: 0.65, unit: m, min: 0.2, max: 2.0, description: diagonal motor-to-motor distance}

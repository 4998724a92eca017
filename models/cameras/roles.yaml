# Which cameras each MAV role carries (paper Sec. 3): the name is the one the
# autonomy's perception uses (models/autonomy/perception.yaml), the file the
# camera the rig renders (models/cameras/<file>.yaml).
landing:
  - {name: bottom, file: landing_bottom}
  - {name: front, file: landing_front}
picking:
  - {name: down, file: picking_colour}

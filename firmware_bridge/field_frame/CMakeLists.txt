hilrig_module(NAME firmware_bridge_field_frame
  SOURCES src/field_frame.cpp
  DEPENDS firmware_bridge_gnss Eigen3::Eigen)

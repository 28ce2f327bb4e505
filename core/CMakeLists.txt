gcm_add_module(core
  SOURCES src/material.cpp src/packing.cpp src/contact_set.cpp src/options.cpp
    src/radius_distribution.cpp src/law_config.cpp src/law_reader.cpp src/atomic_file.cpp
  PUBLIC_DEPS Eigen3::Eigen)

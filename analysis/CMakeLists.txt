# analysis: coordination, neighbours, pressures, force and contact-radius networks, bond
# order, the paper's fitted laws and the report (docs/design.md §2). Depends on core and
# fitting only; nlohmann-json, fmt, GSL (spherical harmonics) and nanoflann (k nearest
# neighbours) stay behind the .cpp files.
gcm_add_module(analysis
  SOURCES
    src/binomial.cpp
    src/bond_order.cpp
    src/bulk.cpp
    src/coordination.cpp
    src/distribution_fit.cpp
    src/ensemble.cpp
    src/force_chains.cpp
    src/force_network.cpp
    src/frame_analysis.cpp
    src/held_uncertainty.cpp
    src/histogram.cpp
    src/jamming.cpp
    src/law_diagnosis.cpp
    src/laws.cpp
    src/options.cpp
    src/plots.cpp
    src/pressure.cpp
    src/report.cpp
    src/report_json.cpp
    src/run_analysis.cpp
    src/tables.cpp
  PUBLIC_DEPS gcm::core gcm::fitting
  PRIVATE_DEPS nlohmann_json::nlohmann_json fmt::fmt GSL::gsl nanoflann::nanoflann)

# The Python package (python/): a fixture test makes two small runs with the built
# gcm-simulate and a report with gcm-analyze (python/tests/make_runs.py, a few seconds),
# then pytest reads them (GCM_TEST_RUNS). Debian's interpreter by default: the
# python3-numpy, -h5py, -pandas, -pytest, -matplotlib of scripts/install-deps.sh are
# installed for it, not for a python3 that a virtualenv or pyenv puts first on PATH.
find_program(GCM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH
             DOC "Python 3 with numpy, h5py, pandas, pytest and matplotlib")
if(NOT GCM_PYTHON3)
  find_program(GCM_PYTHON3 NAMES python3 REQUIRED)
endif()

set(runs_dir ${CMAKE_CURRENT_BINARY_DIR}/runs)
add_test(NAME gcm_python.MakeRuns
         COMMAND ${GCM_PYTHON3} ${PROJECT_SOURCE_DIR}/python/tests/make_runs.py
                 $<TARGET_FILE:gcm-simulate> $<TARGET_FILE:gcm-analyze> ${runs_dir})
set_tests_properties(gcm_python.MakeRuns PROPERTIES FIXTURES_SETUP gcm_python_runs TIMEOUT 300
                     ENVIRONMENT OMP_WAIT_POLICY=passive)

# -p no:cacheprovider and PYTHONDONTWRITEBYTECODE: nothing is written into the checkout.
add_test(NAME gcm_python.Pytest
         COMMAND ${GCM_PYTHON3} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(gcm_python.Pytest PROPERTIES
                     FIXTURES_REQUIRED gcm_python_runs TIMEOUT 300
                     ENVIRONMENT "GCM_TEST_RUNS=${runs_dir};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")

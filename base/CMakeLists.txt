# base: error text, the TeimOrbit file syntax shared by roads (.rdf) and core (.tir), and
# the Welch spectral estimator (FFTW) and spectral peak picking used by roads, linear and
# the validation jobs.
add_library(rotyre_base STATIC rt_error.c rt_file.c teim.c name_set.c api_common.c welch.c spectrum_peak.c resonance_peaks.c
            libguard.c malloc_policy.c)
target_include_directories(rotyre_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# libfftw3_threads: fftw_make_planner_thread_safe (libguard.c); Threads: the guards' mutexes
find_package(Threads REQUIRED)
target_link_libraries(rotyre_base PUBLIC ${FFTW3_THREADS_LIB} PkgConfig::FFTW3 Threads::Threads ${M_LIB})

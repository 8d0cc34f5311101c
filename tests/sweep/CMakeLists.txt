cmasim_add_test(sweep_tests SOURCES spec_test.cpp run_test.cpp batch_test.cpp
                LIBS cmasim_sweep cmasim_batch yaml-cpp)

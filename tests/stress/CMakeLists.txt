cmasim_add_test(stress_tests SOURCES stress_test.cpp campaign_test.cpp LIBS cmasim_stress)

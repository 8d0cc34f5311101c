cmasim_add_test(outdir_tests SOURCES output_dir_test.cpp LIBS cmasim_outdir)

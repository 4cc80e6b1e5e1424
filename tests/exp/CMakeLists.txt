thor_add_test(exp_test SOURCES curves_test.cc sweep_test.cc LABELS unit)

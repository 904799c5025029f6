seanav_add_test(factors_so3_manifold_test SOURCES so3_manifold_test.cc DEPS seanav::factors)

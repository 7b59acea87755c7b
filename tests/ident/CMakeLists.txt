cmracd_add_test(ident_online_tests
  SOURCES
    arx_regressor_test.cpp
    rls_test.cpp
    riv_test.cpp
    sl_test.cpp
    identifier_convergence_test.cpp
    identifier_noise_bias_test.cpp
    identifier_tracking_test.cpp
    identifier_excitation_test.cpp
    identifier_allocation_test.cpp
    admissible_set_test.cpp
    change_detector_test.cpp
  LIBS cmracd_ident cmracd_allocation_counter)

cmracd_add_test(ident_batch_tests
  SOURCES
    batch_arx_test.cpp
    batch_iv_test.cpp
    riv_batch_equivalence_test.cpp
  LIBS cmracd_ident)


rotorstudy_test(control_hhc_test SOURCES hhc_controller_test.cc flap_input_test.cc
  LIBS rotorstudy_engine_control LABELS fast)
rotorstudy_test(control_rotor_plant_test SOURCES rotor_plant_test.cc
  LIBS rotorstudy_engine_problem LABELS slow)

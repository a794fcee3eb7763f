# Integrator tests: energy conservation of an elastic gas, time-step limits.
dem_add_test(integrate_energy_test integrate/energy_test.cpp)
dem_add_test(integrate_time_step_test integrate/time_step_test.cpp)

dem_add_test(world_smoke_test world/smoke_test.cpp)
# Reproducibility: thread-count independence and restart identity.
dem_add_test(world_reproducibility_test world/reproducibility_test.cpp)
# The particle split between threads shared by a step's loops.
dem_add_test(world_thread_split_test world/thread_split_test.cpp)
# The owned-forces phase: each thread its own particles inside the pair forces' region.
dem_add_test(world_owned_forces_test world/owned_forces_test.cpp)
# A call's steps begun inside the step before: every effect between steps still served in step.
dem_add_test(world_fused_steps_test world/fused_steps_test.cpp)
# The tangential and rolling history the World keeps per pair: turned with the pair, carried
# through rebuilds and sorts into the blocks it has, dropped when the contact opens.
dem_add_test(world_tangential_history_test world/tangential_history_test.cpp)
# A friction switch is the World's state, not the model's; checkpoints carry it.
dem_add_test(world_friction_switch_test world/friction_switch_test.cpp)

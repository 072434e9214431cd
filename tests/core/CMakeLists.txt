eom_add_test(core_bicycle test_bicycle.c)
eom_add_test(core_smd test_smd.c)
eom_add_test(core_pendulum test_pendulum.c)
eom_add_test(core_preload test_preload.c)

eom_add_test(core_bicycle test_bicycle.c)
eom_add_test(core_smd test_smd.c)

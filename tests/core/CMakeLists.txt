eom_add_test(core_bicycle test_bicycle.c)

kicklab_test(opt_task DEPS kicklab_tasks)

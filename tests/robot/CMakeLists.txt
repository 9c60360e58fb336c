kicklab_test(robot DEPS kicklab_robot)

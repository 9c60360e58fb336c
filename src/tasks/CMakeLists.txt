# Scenarios on the embedded simulator with a measured outcome: what tests assert, what `kicklab bench`
# prints and, later, what optimizers maximize.
kicklab_library(tasks DEPS kicklab_match kicklab_agent kicklab_server kicklab_opt)

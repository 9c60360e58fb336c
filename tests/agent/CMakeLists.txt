kicklab_test(agent DEPS kicklab_agent kicklab_match kicklab_server)
# The end-to-end tests run the kicklab binary (`kicklab agent`, `kicklab server`, scripts/start.sh).
if(TARGET test_agent)
  add_dependencies(test_agent kicklab)
endif()

# Issue 10's acceptance: whole games of team play on the embedded simulator (one binary of its own, so
# ctest runs these long games beside the other tests).
kicklab_test(match_team_play DEPS kicklab_match kicklab_server fmt::fmt)

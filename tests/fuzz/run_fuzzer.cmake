# Runs the fuzzer for a bounded time on a fresh seed corpus. Arguments: FUZZER, SHARED_DIR, WORK_DIR, SECONDS.
file(REMOVE_RECURSE ${WORK_DIR})
set(SEEDS ${WORK_DIR}/seeds)
set(CORPUS ${WORK_DIR}/corpus)
set(ARTIFACTS ${WORK_DIR}/artifacts)
file(MAKE_DIRECTORY ${SEEDS} ${CORPUS} ${ARTIFACTS})

# Built-in seeds: one of each kind of message, so the run is meaningful without the shared folder.
set(_builtin
  "(scene rsg/agent/nao/nao_hetero.rsg 3)(init (unum 1)(teamname Test))(beam -3.0 0.0 0.0)(syn)"
  "(he1 1.0)(rle3 -2.5)(say hello)(pass)(syn)"
  "(ball (pos 1.0 2.0 0.042)(vel 0 0 0))(agent (unum 1)(team Left)(move -6.0 -1.0 0.4 90))(playMode PlayOn)"
  "(kickOff None)(score (left 2)(right 1))(select)(kill (unum 2)(team Left))(repos (unum 1)(team Right))(reqfullstate)(killsim)"
  "(time (now 1.16))(GS (unum 1) (team left) (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))(hear Test 0.00 self hi)(GYR (n torso) (rt -0.00 -0.00 0.00))(ACC (n torso) (a -0.00 -0.00 29.42))(HJ (n hj1) (ax 0.00))(FRP (n lf) (c 0.00 -0.01 -0.01) (f -0.00 -0.01 103.49))"
  "(See (P (id 0)) (P (team Test) (id 2)))"
  "(See (G2R (pol 18.03 -9.44 0.86)) (B (pol 18.57 -5.03 -1.50)) (P (team Test) (id 1) (head (pol 0.19 -34.70 -21.03))) (L (pol 7.41 59.93 -4.03) (pol 5.13 -60.08 -6.13)))"
  "((FieldLength 30)(play_modes BeforeKickOff PlayOn)(time 0)(play_mode 0))(RSG 0 1)((nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 1 2 0 1)(nd StaticMesh (load models/soccerball.obj))))\n((time 0.04))(RDS 0 1)((nd (SLT 1 0 0 0 0 1 0 0 0 0 1 0 3 2 0 1)(nd StaticMesh)))")
set(_n 0)
foreach(_seed IN LISTS _builtin)
  math(EXPR _n "${_n} + 1")
  file(WRITE ${SEEDS}/builtin_${_n} "${_seed}")
endforeach()
# (No framed seed: CMake strings cannot hold the NUL bytes of a length prefix; the fuzzer finds them.)

# Seeds from the recordings: a sample of lines of every file (the first ones hold the rare items).
set(_fixtures ${SHARED_DIR}/fixtures/rcssserver3d)
if(EXISTS ${_fixtures})
  foreach(_f agent_msgs.txt agent_msgs.txt.sent rules_agent_T1.txt rules_agent_T1.txt.sent rules_agent_O1.txt
             monitor_msgs.txt rules_monitor_msgs.txt)
    if(EXISTS ${_fixtures}/${_f})
      file(STRINGS ${_fixtures}/${_f} _lines LIMIT_COUNT 12)
      set(_i 0)
      foreach(_line IN LISTS _lines)
        math(EXPR _i "${_i} + 1")
        file(WRITE ${SEEDS}/${_f}_${_i} "${_line}")
      endforeach()
    endif()
  endforeach()
  foreach(_f trainer_cmds.json rules_cmds.json)
    if(EXISTS ${_fixtures}/${_f})
      file(READ ${_fixtures}/${_f} _json)
      string(REGEX MATCHALL "\"\\([^\"]*\"" _cmds "${_json}")
      set(_i 0)
      foreach(_c IN LISTS _cmds)
        math(EXPR _i "${_i} + 1")
        string(REGEX REPLACE "^\"(.*)\"$" "\\1" _c "${_c}")
        file(WRITE ${SEEDS}/${_f}_${_i} "${_c}")
      endforeach()
    endif()
  endforeach()
else()
  message(STATUS "shared fixtures not found at ${_fixtures}: built-in seeds only")
endif()

execute_process(
  COMMAND ${FUZZER} -max_total_time=${SECONDS} -rss_limit_mb=2048 -timeout=10 -max_len=16384 -seed=1
          -print_final_stats=1 -artifact_prefix=${ARTIFACTS}/ ${CORPUS} ${SEEDS}
  RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "fuzz_protocol failed (exit ${_rc}); the input that broke it is in ${ARTIFACTS}")
endif()
message(STATUS "fuzz_protocol: no crash in ${SECONDS} s")

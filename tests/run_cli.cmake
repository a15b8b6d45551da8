# Runs `rods deposit` on a tiny scene, `rods info` on its file, and checks the file with h5py.
execute_process(COMMAND ${RODS} deposit --help RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rods deposit --help failed: ${rc}")
endif()
execute_process(COMMAND ${RODS} deposit ${SRC}/tests/data/tiny.toml --out ${OUT} --threads 2 --overwrite
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rods deposit failed: ${rc}")
endif()
execute_process(COMMAND ${RODS} info ${OUT}/run.h5 RESULT_VARIABLE rc OUTPUT_VARIABLE info)
if(NOT rc EQUAL 0 OR NOT info MATCHES "final: 12 rods")
  message(FATAL_ERROR "rods info failed (${rc}):\n${info}")
endif()
execute_process(COMMAND ${RODS} deposit ${SRC}/tests/data/tiny.toml --set particles.cont=3
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "did you mean 'particles.count'")
  message(FATAL_ERROR "bad --set was not rejected with exit code 2 (${rc}): ${err}")
endif()
execute_process(COMMAND /usr/bin/python3 ${SRC}/tests/check_run_file.py ${OUT}/run.h5 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "h5py check of the run file failed: ${rc}")
endif()
# A two-run campaign end to end: deposits, analysis, summary and figures; a later call resumes what is lost.
file(REMOVE_RECURSE ${OUT}-campaign)
file(MAKE_DIRECTORY ${OUT}-campaign)
execute_process(COMMAND ${RODS} campaign ${SRC}/tests/data/campaign_tiny.toml --quiet
                WORKING_DIRECTORY ${OUT}-campaign RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rods campaign failed (${rc}):\n${log}\n${err}")
endif()
file(STRINGS ${OUT}-campaign/campaign-tiny/summary.csv rows)
list(LENGTH rows n)
if(NOT n EQUAL 3)
  message(FATAL_ERROR "summary.csv should hold a header and 2 runs, has ${n} lines")
endif()
# Each run was analysed on its final state time-averaged (automatic: the last window of 0.2 s or a
# doubling of it), and the force balance of that network is reported.
list(GET rows 0 header)
if(NOT header MATCHES "average_seconds,force_residual_median,settled$")
  message(FATAL_ERROR "summary.csv header lacks the averaging columns: ${header}")
endif()
foreach(i 1 2)
  list(GET rows ${i} row)
  if(NOT row MATCHES ",(0\\.2|0\\.4|0\\.8|1\\.6),[0-9.eE+-]+,[01]$")
    message(FATAL_ERROR "summary.csv row not time-averaged, or without a force balance and settlement: ${row}")
  endif()
endforeach()
# summary.md: the campaign's header, then the seed-averaged table of apps/figures/campaign_table.py.
file(READ ${OUT}-campaign/campaign-tiny/summary.md md)
if(NOT md MATCHES "^# Campaign tiny" OR NOT md MATCHES "\\| bulk area fraction \\|" OR NOT md MATCHES "\\| 1/1 \\|")
  message(FATAL_ERROR "summary.md lacks the campaign header or the table:\n${md}")
endif()
# rods info reads the analysis record back and names the bulk fraction for the state it measured.
file(GLOB campaign_runs ${OUT}-campaign/campaign-tiny/*/run.h5)
list(GET campaign_runs 0 first_run)
execute_process(COMMAND ${RODS} info ${first_run} RESULT_VARIABLE rc OUTPUT_VARIABLE info)
if(NOT rc EQUAL 0 OR NOT info MATCHES "analysis: [0-9]+ rods, d = .*bulk area fraction [0-9.]+ \\(of the time-averaged state")
  message(FATAL_ERROR "rods info does not show the analysis (${rc}):\n${info}")
endif()
foreach(fig snapshots density_profiles volume_fraction orientation correlation principal_polar pressure)
  if(NOT EXISTS ${OUT}-campaign/campaign-tiny/figures/${fig}.png)
    message(FATAL_ERROR "campaign figure ${fig}.png missing")
  endif()
endforeach()
# The campaign's printed lines: what is to do, then the closing line.
if(NOT log MATCHES "campaign tiny: 2 runs, 2 to do \\(0 finished already\\), 2 at once -> campaign-tiny\n"
   OR NOT log MATCHES "\ncampaign tiny: 2 of 2 runs finished and analysed in ")
  message(FATAL_ERROR "rods campaign did not print its plan and closing lines:\n${log}")
endif()
# --status: a line per run and the totals.
function(check_campaign_status run_line totals when)
  execute_process(COMMAND ${RODS} campaign ${SRC}/tests/data/campaign_tiny.toml --status
                  WORKING_DIRECTORY ${OUT}-campaign RESULT_VARIABLE rc OUTPUT_VARIABLE status ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT status MATCHES "\n  ${run_line}\n" OR NOT status MATCHES "\n${totals}\n")
    message(FATAL_ERROR "rods campaign --status ${when} (${rc}):\n${status}\n${err}")
  endif()
endfunction()
check_campaign_status("d3_bo0_seed1             done        finished and analysed"
                      "2 done, 0 running, 0 waiting, 0 stopped, 0 failed, 0 not started" "after the campaign")
# A run whose run file is lost has its checkpoints: --status says so, and the next call (with its
# per-run lines) resumes and analyses that run alone.
file(REMOVE ${OUT}-campaign/campaign-tiny/d3_bo1e3_seed1/run.h5)
check_campaign_status("d3_bo1e3_seed1           stopped     has checkpoints; carries on when resubmitted"
                      "1 done, 0 running, 0 waiting, 1 stopped, 0 failed, 0 not started" "after a lost run file")
execute_process(COMMAND ${RODS} campaign ${SRC}/tests/data/campaign_tiny.toml
                WORKING_DIRECTORY ${OUT}-campaign RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
if(NOT rc EQUAL 0
   OR NOT log MATCHES "^campaign tiny: 2 runs, 1 to do \\(1 finished already\\), 2 at once -> campaign-tiny\n"
   OR NOT log MATCHES "\nstart  d3_bo1e3_seed1           resume\ndone   d3_bo1e3_seed1           resume exit 0, "
   OR NOT log MATCHES "\nstart  d3_bo1e3_seed1           analyze\ndone   d3_bo1e3_seed1           analyze exit 0, "
   OR log MATCHES "d3_bo0_seed1")
  message(FATAL_ERROR "rods campaign did not resume the run alone (${rc}):\n${log}\n${err}")
endif()

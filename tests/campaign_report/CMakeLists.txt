# Campaign reports and batch backends (label campaign). Added from tests/CMakeLists.txt.
# report_inputs: campaign_report.py on the synthetic fixture and on broken inputs (exit 2 with
# file:line:col), Spearman against hand values; browser:*: the report in headless Chromium;
# sample_*: a stratified sample through Slurm / GNU parallel equals a local run (needs bin/campaign;
# SKIP (77) while it is not built, or when Slurm cannot start).
set(_here ${CMAKE_CURRENT_SOURCE_DIR})
set(_work ${CMAKE_BINARY_DIR}/campaign_report)
add_test(NAME campaign_report:report_inputs
         COMMAND /usr/bin/python3 ${_here}/report_test.py ${_work}/inputs)
foreach(c IN ITEMS good missing_image corrupt_summary)
  add_test(NAME campaign_report:browser_${c} COMMAND bash ${_here}/browser_test.sh ${c} ${_work}/browser_${c})
endforeach()
set_tests_properties(campaign_report:report_inputs campaign_report:browser_good
                     campaign_report:browser_missing_image campaign_report:browser_corrupt_summary
                     PROPERTIES LABELS campaign TIMEOUT 120 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
foreach(b IN ITEMS slurm parallel)
  add_test(NAME campaign_report:sample_${b}
           COMMAND bash ${_here}/sample_equivalence.sh ${b} ${CMAKE_BINARY_DIR}/bin/campaign
                   ${CMAKE_SOURCE_DIR}/config/campaigns/test_plan.yaml 12 ${_work}/sample_${b}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(campaign_report:sample_${b} PROPERTIES LABELS campaign TIMEOUT 900
                       SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endforeach()

# The report on real output: a 12-row sample flown by bin/campaign, then check_report.sh (~20-40 s).
add_test(NAME campaign_report:real_sample
         COMMAND bash ${_here}/real_report.sh ${CMAKE_BINARY_DIR}/bin/campaign ${_work}/real_sample
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(campaign_report:real_sample PROPERTIES LABELS campaign TIMEOUT 300 SKIP_RETURN_CODE 77)

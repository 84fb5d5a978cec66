# The report page in a real browser: a node script (playwright-core from the report viewer's npm
# packages) that runs a small sweep, writes its report and opens it in headless Chromium.
find_program(RIBO_NODE node REQUIRED)
add_test(NAME ReportPage.OpensInHeadlessChromiumWithEveryFigure
  COMMAND ${RIBO_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/report_page_test.mjs
    --master $<TARGET_FILE:ribo-master>
    --node-modules ${PROJECT_BINARY_DIR}/master/report-web/node_modules)
set_tests_properties(ReportPage.OpensInHeadlessChromiumWithEveryFigure PROPERTIES
  LABELS multiprocess TIMEOUT 300)

# The live dashboard in a real browser: a sweep with --dashboard, killed and resumed under the
# open page.
add_test(NAME Dashboard.GrowsLiveAndGoesOnThroughAResumeWithNoPointTwice
  COMMAND ${RIBO_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_test.mjs
    --master $<TARGET_FILE:ribo-master>
    --node-modules ${PROJECT_BINARY_DIR}/master/report-web/node_modules)
set_tests_properties(Dashboard.GrowsLiveAndGoesOnThroughAResumeWithNoPointTwice PROPERTIES
  LABELS multiprocess TIMEOUT 300)

# A sweep split across two masters by treatments, reported together, against the unsplit sweep.
add_test(NAME Report.ASplitSweepReportedTogetherIsTheUnsplitOne
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/split_sweep_test.py
    $<TARGET_FILE:ribo-master>)
set_tests_properties(Report.ASplitSweepReportedTogetherIsTheUnsplitOne PROPERTIES
  LABELS multiprocess TIMEOUT 300)

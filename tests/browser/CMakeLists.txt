# Browser tests (issue 5): headless Chromium loads the sweep gallery and a run report from disk.
# Skipped (GTEST_SKIP) when /usr/bin/chromium is absent; install it with scripts/install-deps.sh --with-browser.
ag_add_test(report_browser_tests browser
  browser_test.cpp
  LIBS ag_report)
add_dependencies(report_browser_tests areagraph)

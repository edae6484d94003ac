// Statistical studies: tens of seeds that check an estimator's numbers (its
// bias, its reported stds against its scatter). Those numbers are the same
// in every build, and the plain build checks them; under ASan + UBSan a study
// takes a minute of CI for code paths that the other tests already run
// there. ODOCAL_SKIP_STUDY_IF_SANITIZED() skips a study in the sanitizer
// build (docs/testing.md, "Statistical studies").
#ifndef ODOCAL_TESTS_TEST_UTIL_STUDY_H_
#define ODOCAL_TESTS_TEST_UTIL_STUDY_H_

#include "gtest/gtest.h"

#ifdef ODOCAL_SANITIZED
#define ODOCAL_SKIP_STUDY_IF_SANITIZED() \
  GTEST_SKIP() << "a statistical study: checked by the plain build"
#else
#define ODOCAL_SKIP_STUDY_IF_SANITIZED() static_cast<void>(0)
#endif

#endif  // ODOCAL_TESTS_TEST_UTIL_STUDY_H_

// Writing small input files for the io tests.
#ifndef ODOCAL_TESTS_IO_TEST_FILES_H_
#define ODOCAL_TESTS_IO_TEST_FILES_H_

#include <fstream>
#include <string>

namespace odocal::testing {

// Writes 'text' as the whole content of the file at 'path'.
inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_IO_TEST_FILES_H_

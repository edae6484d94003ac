// libFuzzer target: the strict CSV reader (src/odocal/io/csv.cc) on
// arbitrary bytes, with and without a header, its typed field parsers on
// every field it accepts and its header matching by name. Must never crash,
// hang or trip ASan/UBSan.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "odocal/io/csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace odocal::internal;
  const std::string content(reinterpret_cast<const char*>(data), size);
  std::string error;
  CsvTable table;
  CsvOptions with_header;
  if (ParseCsv(content, "fuzz.csv", with_header, &table, &error)) {
    for (const CsvRow& row : table.rows) {
      for (size_t column = 0; column < row.fields.size(); ++column) {
        double value = 0.0;
        int64_t integer = 0;
        CsvFiniteDouble(
            table, row, static_cast<int>(column), "c", &value, &error);
        CsvInt64(table, row, static_cast<int>(column), "c", &integer, &error);
      }
    }
    CheckCsvHeader(table, {"t_s", "left_ticks", "right_ticks"}, &error);
    std::vector<int> columns;
    std::vector<std::string> unknown;
    if (FindCsvColumns(table,
                       {"t_s", "left_ticks", "right_ticks"},
                       &columns,
                       &unknown,
                       &error)) {
      UnknownColumnsWarning(table, unknown);
    }
  }
  CsvOptions optiodom_run;
  optiodom_run.has_header = false;
  optiodom_run.expected_columns = 6;
  optiodom_run.column_names = {"t_s", "x", "y", "yaw", "right", "left"};
  ParseCsv(content, "fuzz.csv", optiodom_run, &table, &error);
  CsvOptions ragged;
  ragged.has_header = false;
  ParseCsv(content, "fuzz.csv", ragged, &table, &error);
  QuoteForMessage(content);
  return 0;
}

// NoiseModel, PaperNoiseModel and ParseNoiseModel of odocal/track_design.h.
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "glog/logging.h"
#include "odocal/design/input_checks.h"
#include "odocal/io/csv.h"
#include "odocal/track_design.h"

namespace odocal {
namespace {

using internal::Fail;

// The points of a "table:FILE" noise model (ParseNoiseModel).
bool LoadNoiseTable(const std::string& path,
                    std::vector<std::pair<double, double>>* table,
                    std::string* error) {
  // The CSV reader fills its message unconditionally.
  std::string message;
  if (error == nullptr) error = &message;
  internal::CsvOptions csv_options;
  csv_options.skip_comments_and_blank_lines = true;
  internal::CsvTable csv;
  if (!internal::ReadCsvFile(path, csv_options, &csv, error) ||
      !internal::CheckCsvHeader(csv, {"side_m", "std_m"}, error)) {
    return false;
  }
  if (csv.rows.empty()) {
    return Fail(error,
                path + ":" + std::to_string(csv.header_line) +
                    ": the noise table has no rows");
  }
  std::vector<std::pair<double, double>> points;
  for (const internal::CsvRow& row : csv.rows) {
    const std::string where = internal::CsvLocation(csv, row);
    double side_m = 0.0;
    double std_m = 0.0;
    if (!internal::CsvFiniteDouble(csv, row, 0, "side_m", &side_m, error) ||
        !internal::CsvFiniteDouble(csv, row, 1, "std_m", &std_m, error)) {
      return false;
    }
    if (!(side_m > 0.0)) return Fail(error, where + "side_m: must be > 0");
    if (!(std_m >= 0.0)) return Fail(error, where + "std_m: must be >= 0");
    if (!points.empty() && !(side_m > points.back().first)) {
      return Fail(error,
                  where +
                      "side_m: must be larger than the previous "
                      "row's (rows sorted by side, no repeats)");
    }
    points.emplace_back(side_m, std_m);
  }
  *table = std::move(points);
  return true;
}

bool ParseLinearNoiseModel(const std::string& spec,
                           const std::string& value,
                           NoiseModel* model,
                           std::string* error) {
  double std_per_m = 0.0;
  if (!internal::ParseFiniteDouble(value, &std_per_m) || std_per_m < 0.0) {
    return Fail(error,
                "noise: linear:STD_PER_M needs a finite number >= 0, "
                "got \"" +
                    value + "\"");
  }
  NoiseModel out;
  out.type = NoiseModel::Type::kLinear;
  out.std_per_m = std_per_m;
  out.spec = spec;
  *model = out;
  return true;
}

bool ParseTableNoiseModel(const std::string& spec,
                          const std::string& path,
                          NoiseModel* model,
                          std::string* error) {
  if (path.empty()) return Fail(error, "noise: table:FILE needs a file");
  NoiseModel out;
  out.type = NoiseModel::Type::kTable;
  out.spec = spec;
  if (!LoadNoiseTable(path, &out.table, error)) return false;
  *model = out;
  return true;
}

}  // namespace

double NoiseModel::EndpointStdM(double side_m) const {
  if (type == Type::kLinear) return std_per_m * side_m;
  const std::vector<std::pair<double, double>>& points =
      type == Type::kPaper && table.empty() ? PaperNoiseModel().table : table;
  if (points.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (side_m <= points.front().first) {
    return points.front().second * side_m / points.front().first;
  }
  if (side_m >= points.back().first) {
    return points.back().second * side_m / points.back().first;
  }
  for (size_t i = 1; i < points.size(); ++i) {
    if (side_m <= points[i].first) {
      const double fraction = (side_m - points[i - 1].first) /
                              (points[i].first - points[i - 1].first);
      return points[i - 1].second +
             fraction * (points[i].second - points[i - 1].second);
    }
  }
  return points.back().second;  // Unreachable.
}

bool NoiseModel::IsValid(std::string* error) const {
  if (type == Type::kLinear) {
    if (!(std_per_m >= 0.0) || !std::isfinite(std_per_m)) {
      return Fail(error,
                  "noise: linear std per metre must be a finite number >= 0");
    }
    return true;
  }
  if (type == Type::kPaper && table.empty()) return true;
  if (table.empty()) return Fail(error, "noise: the table has no points");
  for (size_t i = 0; i < table.size(); ++i) {
    if (!internal::IsPositiveFinite(table[i].first) ||
        !(table[i].second >= 0.0) || !std::isfinite(table[i].second)) {
      return Fail(error,
                  "noise: table point " + std::to_string(i + 1) +
                      ": side must be > 0 and std >= 0");
    }
    if (i > 0 && !(table[i].first > table[i - 1].first)) {
      return Fail(error, "noise: table sides must be strictly increasing");
    }
  }
  return true;
}

NoiseModel PaperNoiseModel() {
  NoiseModel model;
  model.type = NoiseModel::Type::kPaper;
  model.table = {{1.0, 0.057}, {2.0, 0.122}, {3.0, 0.229}, {4.0, 0.293}};
  model.spec = "paper";
  return model;
}

bool ParseNoiseModel(const std::string& spec,
                     NoiseModel* model,
                     std::string* error) {
  CHECK(model != nullptr);
  const std::string linear = "linear:";
  const std::string table = "table:";
  if (spec == "paper") {
    *model = PaperNoiseModel();
    return true;
  }
  if (spec.rfind(linear, 0) == 0) {
    return ParseLinearNoiseModel(
        spec, spec.substr(linear.size()), model, error);
  }
  if (spec.rfind(table, 0) == 0) {
    return ParseTableNoiseModel(spec, spec.substr(table.size()), model, error);
  }
  return Fail(error,
              "noise: expected paper, linear:STD_PER_M or table:FILE, "
              "got \"" +
                  spec + "\"");
}

}  // namespace odocal

// The motions log of a relative-motions run; see io/motion_log.h.
#include "odocal/io/motion_log.h"

#include <array>
#include <sstream>
#include <string_view>

#include "odocal/files.h"
#include "odocal/io/csv.h"
#include "odocal/io/csv_scan.h"

namespace odocal::internal {
namespace {

// The columns a motions log may have, in the order of kColumnNames.
enum Column { kT, kDt, kLeft, kRight, kDx, kDy, kDyaw, kNumColumns };

const std::vector<std::string>& ColumnNames() {
  static const std::vector<std::string>* const names =
      new std::vector<std::string>{
          "t_s", "dt_s", "left_rad", "right_rad", "dx_m", "dy_m", "dyaw_rad"};
  return *names;
}

// The header of a motions log with position, for messages.
const char kExpectedHeader[] = "dt_s,left_rad,right_rad,dx_m,dy_m,dyaw_rad";

class MotionLogReader : public CsvVisitor {
 public:
  MotionLogReader(std::vector<RelativeMotion>* motions, bool* yaw_only)
      : motions_(motions), yaw_only_(yaw_only) {}

  bool OnHeader(const CsvTable& table,
                size_t max_rows,
                std::string* error) override {
    std::vector<std::string> unknown;
    if (!FindCsvColumns(table, ColumnNames(), &columns_, &unknown, error)) {
      return false;
    }
    const std::string where =
        table.file + ":" + std::to_string(table.header_line) + ": ";
    if (!unknown.empty()) {
      *error = where + "header: unknown column " +
               CsvExcerpt(table, unknown.front()) + " (a motions log has " +
               "[t_s,]" + kExpectedHeader +
               ", or no dx_m,dy_m for a yaw-only sensor)";
      return false;
    }
    for (const Column column : {kDt, kLeft, kRight, kDyaw}) {
      if (columns_[column] < 0) {
        *error = where + ColumnNames()[column] + ": missing column (header " +
                 CsvExcerpt(table, HeaderText(table)) + ", expected [t_s,]" +
                 kExpectedHeader + ")";
        return false;
      }
    }
    if ((columns_[kDx] < 0) != (columns_[kDy] < 0)) {
      const Column missing = columns_[kDx] < 0 ? kDx : kDy;
      *error = where + ColumnNames()[missing] +
               ": missing column; give dx_m and dy_m (a lidar or visual "
               "odometry) or neither (a yaw-only sensor, a gyro)";
      return false;
    }
    *yaw_only_ = columns_[kDx] < 0;
    motions_->reserve(max_rows);
    return true;
  }

  bool OnRow(const CsvTable& table,
             int line,
             const std::vector<std::string_view>& fields,
             std::string* error) override {
    std::array<double, kNumColumns> values{};
    for (int column = 0; column < kNumColumns; ++column) {
      const int index = columns_[column];
      if (index < 0) continue;
      if (!CsvFieldFiniteDouble(table,
                                line,
                                fields[static_cast<size_t>(index)],
                                ColumnNames()[column],
                                &values[column],
                                error)) {
        return false;
      }
    }
    if (!(values[kDt] > 0.0)) {
      *error = CsvLocation(table, line) + "dt_s: must be > 0, got " +
               CsvExcerpt(table, fields[static_cast<size_t>(columns_[kDt])]);
      return false;
    }
    if (columns_[kT] >= 0 && !motions_->empty() &&
        !(values[kT] > motions_->back().t_s)) {
      *error = CsvLocation(table, line) + "t_s: time does not increase (" +
               FormatDouble(values[kT]) + " after " +
               FormatDouble(motions_->back().t_s) + ")";
      return false;
    }
    RelativeMotion motion;
    motion.t_s = values[kT];
    motion.dt_s = values[kDt];
    motion.left_rad = values[kLeft];
    motion.right_rad = values[kRight];
    motion.sensor_motion = {values[kDx], values[kDy], values[kDyaw]};
    motions_->push_back(motion);
    return true;
  }

  bool OnEnd(const CsvTable& table, std::string* error) override {
    if (motions_->empty()) {
      *error = table.file + ":" + std::to_string(table.header_line + 1) +
               ": dt_s: no intervals (a header only); a motions log needs "
               "at least one row";
      return false;
    }
    return true;
  }

 private:
  static std::string HeaderText(const CsvTable& table) {
    std::string text;
    for (const std::string& name : table.header) {
      text += (text.empty() ? "" : ",") + name;
    }
    return text;
  }

  std::vector<RelativeMotion>* const motions_;
  bool* const yaw_only_;
  std::vector<int> columns_;
};

}  // namespace

bool ReadMotionLog(const std::string& path,
                   bool show_excerpts,
                   std::vector<RelativeMotion>* motions,
                   bool* yaw_only,
                   std::string* error) {
  motions->clear();
  CsvOptions csv;
  csv.show_excerpts = show_excerpts;
  csv.count_rows = true;
  MotionLogReader reader(motions, yaw_only);
  return ScanCsvFile(path, csv, &reader, error);
}

std::string MotionLogCsv(const std::vector<RelativeMotion>& motions,
                         bool yaw_only) {
  bool increasing = true;
  for (size_t i = 1; i < motions.size(); ++i) {
    increasing = increasing && motions[i].t_s > motions[i - 1].t_s;
  }
  std::ostringstream csv;
  if (increasing) csv << "t_s,";
  csv << (yaw_only ? "dt_s,left_rad,right_rad,dyaw_rad\n"
                   : "dt_s,left_rad,right_rad,dx_m,dy_m,dyaw_rad\n");
  for (const RelativeMotion& motion : motions) {
    if (increasing) csv << FormatDouble(motion.t_s) << ',';
    csv << FormatDouble(motion.dt_s) << ',' << FormatDouble(motion.left_rad)
        << ',' << FormatDouble(motion.right_rad) << ',';
    if (!yaw_only) {
      csv << FormatDouble(motion.sensor_motion.x_m) << ','
          << FormatDouble(motion.sensor_motion.y_m) << ',';
    }
    csv << FormatDouble(motion.sensor_motion.yaw_rad) << '\n';
  }
  return csv.str();
}

}  // namespace odocal::internal

// Number text shared by the result table, the ROS parameter file and the SVG
// report.
#ifndef ODOCAL_FLEET_TEXT_FORMAT_H_
#define ODOCAL_FLEET_TEXT_FORMAT_H_

#include <string>

namespace odocal::internal {

// 'value' with 'decimals' digits after the point, as printf "%.*f" writes it
// (std::to_chars), or 'non_finite' when 'value' is infinite or nan.
std::string FormatFixed(double value,
                        int decimals,
                        const std::string& non_finite);

// odocal::FormatDouble (shortest round trip), with ".0" appended where the
// text would read as an integer: "4" -> "4.0", so that YAML (and a reader)
// sees a float. ros2 parameters typed double reject an integer value.
std::string FormatFloat(double value);

}  // namespace odocal::internal

#endif  // ODOCAL_FLEET_TEXT_FORMAT_H_

// Text shared by the result table, the ROS parameter file and the SVG
// report: number formatting, and names made safe to print.
#ifndef ODOCAL_FLEET_TEXT_FORMAT_H_
#define ODOCAL_FLEET_TEXT_FORMAT_H_

#include <string>

#include "odocal/files.h"  // PrintableText.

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

// 'value' with 'digits' significant digits, as printf "%.*g" writes it
// (std::to_chars): FormatSignificant(1.23456e-5, 2) is "1.2e-05".
std::string FormatSignificant(double value, int digits);

// 'value' with 'digits' significant digits in fixed notation, trailing
// zeros kept (they state the precision) and at least one decimal, so that
// YAML reads a float: FormatFloat(0.99, 6) is "0.990000", FormatFloat(1.0,
// 9) "1.00000000". (A value that rounds up to the next power of ten, such as
// 0.9999999999 to 9 digits, shows one digit more.)
std::string FormatFloat(double value, int digits);

// PrintableText (one printable line of text from a file) is util's:
// odocal/files.h.

}  // namespace odocal::internal

#endif  // ODOCAL_FLEET_TEXT_FORMAT_H_

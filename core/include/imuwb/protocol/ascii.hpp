#pragma once
// Parsing of the VN-100 asynchronous ASCII messages (vectornav-protocol.md sections 1.2-1.3):
// YPR, QTN, QMR, MAG, ACC, GYR, MAR, YMR, YBA, YIA, IMU, DTV, each optionally followed by the
// ",Sxxxx" status (exactly 4 hex digits) and ",Tnnnn" count (decimal) fields. The device puts S
// first; the reverse order is accepted too, each at most once.
// Values are converted to the SI units documented in protocol/sample.hpp: Gauss -> T, deg -> rad
// (angles and DTV delta theta), kPa -> Pa; quaternions arrive x, y, z, w and are stored as sent
// (not normalised). Messages with only Euler angles or only a quaternion get the other form
// filled in (quat_from_ypr / ypr_from_quat) and both field bits set. IMU sets
// field::Uncompensated. DTV's dt has no field bit of its own: it is valid with DeltaTheta.
// Numbers: any width, optional '+', locale independent, no NaN/inf (number.hpp).
#include <cstddef>
#include <string>
#include <string_view>

#include "imuwb/protocol/line.hpp"
#include "imuwb/protocol/sample.hpp"

namespace imuwb::protocol {

// "YMR" -> MessageKind::YMR; any other code (including "ERR", "RRG") -> MessageKind::Unknown.
MessageKind kind_from_code(std::string_view code) noexcept;

// True for the codes of the asynchronous data messages this parser understands.
bool is_async_data_code(std::string_view code) noexcept;

// The three-letter code of a MessageKind ("YMR"), or "" for Unknown and Binary.
std::string_view code_of(MessageKind kind) noexcept;

// Number of data fields a message carries after its header, without the optional S/T fields
// (YMR: 12). 0 for Unknown and Binary.
std::size_t data_field_count(MessageKind kind) noexcept;

// Parses one complete line ("$VNYMR,...*hh", line ending tolerated): verifies framing + checksum
// with check_line (protocol/line.hpp), then fields. On failure returns false and, if
// error != nullptr, says why (which field index, what was expected). On success `out` is fully
// reset and filled; out.raw = the line without its ending.
bool parse_ascii_sample(std::string_view line, Sample& out, std::string* error = nullptr);

// The verdict of parse_ascii_sample(line, scratch, error), for callers that only count good
// samples: `check` must be check_line(line). A line whose fields the fast path accepts is
// accepted without storing, converting or deriving any value (no quat_from_ypr); anything else
// goes through parse_ascii_sample, so the result and the error message are the same. `scratch`
// is left in an unspecified state.
bool ascii_sample_ok(std::string_view line, const LineCheck& check, Sample& scratch,
                     std::string* error = nullptr);

// Parses the comma-separated data fields of a message of the given kind (everything after the
// header, e.g. for "$VNYMR,a,b,...*hh" the text "a,b,..."), without framing or checksum. Used for
// register read replies that share the message layout ("$VNRRG,27,<12 fields>"). `out.raw` is
// left empty; field numbers in errors count from 1 after the header.
bool parse_ascii_fields(MessageKind kind, std::string_view fields, Sample& out,
                        std::string* error = nullptr);

// The register whose read reply carries the same fields as an async message (YMR -> 27), or -1.
int register_of(MessageKind kind) noexcept;

}  // namespace imuwb::protocol

#include "gazed/drivers/val_line.hpp"

#include <cmath>

namespace gazed::drivers {

std::optional<ValLineReject> val_sample_range_error(const ValSample& sample) {
  const bool compound = sample.kind == ValSample::Kind::compound;
  for (std::size_t i = 0; i < sample.values.size(); ++i) {
    const double v = sample.values[i];
    if (!std::isfinite(v)) return ValLineReject::not_a_number;
    if (compound && i < 3) {
      if (std::fabs(v) > kValPositionMaxMm) return ValLineReject::position_range;
    } else if (std::fabs(v) > kValAngleMaxDeg) {
      return ValLineReject::angle_range;
    }
  }
  return std::nullopt;
}

bool val_sample_in_range(const ValSample& sample) { return !val_sample_range_error(sample).has_value(); }

ValLine parse_val_line(std::string_view line, const ValLineSyntax& syntax) {
  ValLine out;
  auto reject = [&out](ValLineReject r) {
    out.kind = ValLine::Kind::rejected;
    out.reason = r;
    return out;
  };
  if (line.size() > kValLineMaxBytes) return reject(ValLineReject::too_long);

  const auto fields = split_fields<8>(line);
  std::size_t first_number = 0;
  const std::string_view tag = fields.count > 0 ? fields.field[0] : std::string_view();
  if (tag.size() == 1 && tag[0] == syntax.compound_tag) {
    out.sample.kind = ValSample::Kind::compound;
    first_number = 1;
  } else if (tag.size() == 1 && tag[0] == syntax.precision_tag) {
    out.sample.kind = ValSample::Kind::precision;
    first_number = 1;
  } else if (syntax.refusal && tag == "?") {
    if (fields.count != 1) return reject(ValLineReject::field_count);
    out.kind = ValLine::Kind::refusal;
    return out;
  } else if (syntax.untagged_is_compound) {
    out.sample.kind = ValSample::Kind::compound;
  } else {
    return reject(ValLineReject::unknown_tag);
  }

  if (fields.count != first_number + 6) return reject(ValLineReject::field_count);
  for (std::size_t i = 0; i < 6; ++i) {
    const auto d = parse_decimal(fields.field[first_number + i]);
    if (!d) return reject(ValLineReject::not_a_number);
    out.sample.values[i] = d->value;
  }
  if (const auto range = val_sample_range_error(out.sample)) return reject(*range);
  out.kind = ValLine::Kind::sample;
  return out;
}

}  // namespace gazed::drivers

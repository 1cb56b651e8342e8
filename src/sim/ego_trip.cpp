// sim::read_ego_trip: the ego's depart and arrival attributes from the route files (pugixml).
#include "swarmdrive/sim/ego_trip.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

#include "swarmdrive/common/error.hpp"
#include "swarmdrive/common/text.hpp"
#include "xml_file.hpp"

namespace swarmdrive::sim {
namespace {

using detail::parse_sumo_time;

using text::format_number;

/// The attribute as a T (spaces around it allowed); nullopt if absent or not exactly one number.
template <class T = double>
std::optional<T> number_attr(const pugi::xml_node& e, const char* name) {
  return text::parse_number<T>(text::trim(e.attribute(name).value()));
}

/// The depart of the flow's n-th vehicle ("<id>.<n>"), if the flow makes one; nullopt inside:
/// the flow makes it, at a time only SUMO knows (probability, Poisson period). SUMO skips the
/// vehicles scheduled before the run's begin and numbers the rest from 0 (checked with SUMO 1.15).
std::optional<std::optional<double>> flow_depart(const pugi::xml_node& flow, long n,
                                                 double run_begin_s) {
  const double begin = parse_sumo_time(flow.attribute("begin").value()).value_or(run_begin_s);
  const std::optional<double> end = parse_sumo_time(flow.attribute("end").value());
  const std::optional<long> number = number_attr<long>(flow, "number");
  std::optional<double> period = number_attr(flow, "period");
  for (const char* per_hour : {"vehsPerHour", "perHour"}) {
    if (const auto vph = number_attr(flow, per_hour); vph && *vph > 0.0) period = 3600.0 / *vph;
  }
  if (!period && number && end && *number > 0 && !flow.attribute("probability")) {
    period = (*end - begin) / static_cast<double>(*number);
  }
  if (!period || !(*period > 0.0)) {
    if (number && n >= *number) return std::nullopt;
    return std::optional<double>();  // made at a random time (probability, exp(...) period)
  }
  const long skipped = run_begin_s > begin
                           ? static_cast<long>(std::ceil((run_begin_s - begin) / *period - 1e-9))
                           : 0;
  const double depart = begin + static_cast<double>(skipped + n) * *period;
  if (number && skipped + n >= *number) return std::nullopt;
  if (end && depart >= *end) return std::nullopt;
  return std::optional<double>(depart);
}

struct Match {
  pugi::xml_node element;
  std::optional<double> depart_s;
  std::string depart_text;
};

/// The element that defines `id` in the document, if any.
std::optional<Match> find_ego(const pugi::xml_document& doc, const std::string& id,
                              double run_begin_s) {
  std::optional<Match> found;
  detail::for_each_element(doc, [&](const pugi::xml_node& e) {
    if (found) return;
    const std::string_view tag = e.name();
    const std::string_view eid = e.attribute("id").value();
    if (tag == "vehicle" || tag == "trip") {
      if (eid != id) return;
      const char* depart = e.attribute("depart").value();
      found = Match{e, parse_sumo_time(depart), depart};
    } else if (tag == "flow" && !eid.empty() && id.size() > eid.size() + 1 &&
               id.compare(0, eid.size(), eid) == 0 && id[eid.size()] == '.') {
      const std::string_view index = std::string_view(id).substr(eid.size() + 1);
      if (index.find_first_not_of("0123456789") != std::string_view::npos) return;
      const std::optional<long> n = text::parse_number<long>(index);
      if (!n) return;
      if (const auto depart = flow_depart(e, *n, run_begin_s)) {
        found = Match{e, *depart, *depart ? format_number(**depart) : std::string()};
      }
    }
  });
  return found;
}

std::string joined(const std::vector<std::string>& files) {
  std::string out;
  for (const std::string& f : files) out += (out.empty() ? "" : ", ") + f;
  return out;
}

/// The departure must lie in [begin, end) of the run, or the ego never drives.
void check_depart(const Scenario& s, const std::string& file, const Match& m) {
  if (!m.depart_s) return;
  const std::string where = "'" + s.ego_id + "' departs at " + m.depart_text + " s in " + file;
  if (*m.depart_s >= s.end_s()) {
    const std::string end = s.begin_s == 0.0
                                ? "sim.duration = " + format_number(s.duration_s) + " s"
                                : "begin " + format_number(s.begin_s) + " s + sim.duration " +
                                      format_number(s.duration_s) + " s";
    throw InputError(s.file + ": ego.id " + where + ", not before the end of the run (" + end +
                     ")");
  }
  if (*m.depart_s < s.begin_s - 5e-4) {
    throw InputError(s.file + ": ego.id " + where + ", before the begin of the run (" +
                     format_number(s.begin_s) + " s): SUMO skips it");
  }
}

}  // namespace

EgoTrip read_ego_trip(const Scenario& scenario) {
  std::vector<std::string> files;
  if (scenario.sumocfg.empty()) {
    files = scenario.routes;
    files.insert(files.end(), scenario.additional.begin(), scenario.additional.end());
  } else {
    files = scenario.sumocfg_settings.route_files;
    const auto& a = scenario.sumocfg_settings.additional_files;
    files.insert(files.end(), a.begin(), a.end());
  }
  bool skipped_gzip = false;
  for (const std::string& file : files) {
    const std::string bytes = detail::read_file_bytes(file);
    if (text::is_gzip(bytes)) {  // SUMO reads .xml.gz; swarmdrive does not scan it
      skipped_gzip = true;
      continue;
    }
    pugi::xml_document doc;
    detail::parse_xml(file, bytes, doc);
    const std::optional<Match> m = find_ego(doc, scenario.ego_id, scenario.begin_s);
    if (!m) continue;
    check_depart(scenario, file, *m);
    EgoTrip trip;
    trip.file = file;
    trip.depart_s = m->depart_s;
    trip.arrival_pos_m = number_attr(m->element, "arrivalPos");
    trip.arrival_lane = number_attr<int>(m->element, "arrivalLane");
    trip.arrival_speed_mps = number_attr(m->element, "arrivalSpeed");
    return trip;
  }
  if (skipped_gzip) return {};
  const std::string list = files.empty() ? "none given" : joined(files);
  throw InputError(
      scenario.file + ": ego.id '" + scenario.ego_id +
      "': no <vehicle> or <trip> with this id, nor a <flow> making it, in the route files (" +
      list + ")");
}

}  // namespace swarmdrive::sim

#include "ilm/config/game_script.hpp"

#include <algorithm>
#include <cmath>

#include "yaml_reader.hpp"

namespace ilm {
namespace {

using config_detail::YamlMap;

const std::vector<std::string> kTopKeys = {"version",       "team_number", "opponent_team_number",
                                           "player_number", "packet_rate", "half_duration",
                                           "events"};
const std::vector<std::string> kEventKeys = {"t",        "state",      "half",  "penalize",
                                             "put_back", "unpenalize", "place", "move"};

/// A field frame pose {x, y, theta}; a robot is never put down farther than this from the centre.
constexpr double kMaxCoordinate = 50.0;

Pose2 read_put_down_pose(const YamlMap& event, const std::string& key) {
  const Pose2 p = config_detail::read_pose(event, key);
  if (std::abs(p.x) > kMaxCoordinate || std::abs(p.y) > kMaxCoordinate)
    event.fail(key, "lies more than 50 m from the centre spot");
  return p;
}

std::optional<GameState> state_named(const std::string& name) {
  if (name == "initial") return GameState::Initial;
  if (name == "ready") return GameState::Ready;
  if (name == "set") return GameState::Set;
  if (name == "playing") return GameState::Playing;
  if (name == "finished") return GameState::Finished;
  return std::nullopt;
}

GameScriptEvent read_event(const YamlMap& e, double previous_t, bool& penalized) {
  e.reject_unknown_keys(kEventKeys);
  if (!e.has("t")) e.fail("t", "is missing (every event has its time)");
  GameScriptEvent out;
  out.t = e.number("t");
  if (out.t < 0.0) e.fail("t", "must be >= 0");
  if (out.t < previous_t) e.fail("t", "must not be earlier than the event before it");
  if (e.has("state")) {
    out.state = state_named(e.text("state"));
    if (!out.state) e.fail("state", "must be one of initial, ready, set, playing, finished");
  }
  if (e.has("half")) {
    const std::string half = e.text("half");
    if (half != "first" && half != "second") e.fail("half", "must be first or second");
    out.first_half = half == "first";
  }
  if (e.has("penalize")) {
    const auto& names = game_script_penalties();
    const auto it = std::find(names.begin() + 1, names.end(), e.text("penalize"));
    if (it == names.end()) {
      std::string valid;
      for (std::size_t k = 1; k < names.size(); ++k) valid += (k > 1 ? ", " : "") + names[k];
      e.fail("penalize", "unknown penalty, expected one of " + valid);
    }
    if (penalized) e.fail("penalize", "the robot is penalized already (unpenalize it first)");
    out.penalize = static_cast<int>(it - names.begin());
    penalized = true;
  }
  if (e.has("put_back")) {
    if (out.penalize == 0) e.fail("put_back", "belongs to a penalize event");
    out.put_back = read_put_down_pose(e, "put_back");
  }
  if (out.penalize != 0 && out.penalize != kMotionInSetPenalty && !out.put_back)
    e.fail("penalize", "carries the robot off: put_back (where it is put down) is missing");
  if (out.penalize == kMotionInSetPenalty && out.put_back)
    e.fail("put_back", "motion_in_set is served in place: the robot is not carried");
  if (e.has("unpenalize")) {
    out.unpenalize = e.boolean("unpenalize");
    if (out.unpenalize && out.penalize != 0) e.fail("unpenalize", "cannot be in the event that penalizes");
    if (out.unpenalize && !penalized) e.fail("unpenalize", "the robot is not penalized");
    if (out.unpenalize) penalized = false;
  }
  if (e.has("place")) out.place = read_put_down_pose(e, "place");
  if (e.has("move")) out.move = read_put_down_pose(e, "move");
  if ((out.place || out.move) && out.penalize != 0)
    e.fail(out.place ? "place" : "move", "cannot be in the event that penalizes (put_back says where)");
  if (out.place && out.move) e.fail("move", "cannot be in the event that places");
  if (!out.state && !out.first_half && out.penalize == 0 && !out.unpenalize && !out.place && !out.move)
    e.fail("t", "the event changes nothing (give state, half, penalize, unpenalize, place or move)");
  return out;
}

}  // namespace

const std::vector<std::string>& game_script_penalties() {
  static const std::vector<std::string> names = {
      "none",     "illegal_positioning", "motion_in_set",     "local_game_stuck", "incapable_robot",
      "pick_up",  "ball_holding",        "leaving_the_field", "arms_hands",       "pushing",
      "sent_off", "substitute"};
  return names;
}

GameScript load_game_script(const std::string& path) {
  const YamlMap map(config_detail::load_yaml_file(path), path, "");
  map.reject_unknown_keys(kTopKeys);
  GameScript s;
  config_detail::read_integer(map, "version", 18, 19, s.version);
  config_detail::read_integer(map, "team_number", 0, 255, s.team_number);
  config_detail::read_integer(map, "opponent_team_number", 0, 255, s.opponent_team_number);
  config_detail::read_integer(map, "player_number", 1, 20, s.player_number);
  if (s.opponent_team_number == s.team_number)
    map.fail(map.has("opponent_team_number") ? "opponent_team_number" : "team_number",
             "the two teams must have different numbers");
  config_detail::read_number(map, "packet_rate", 0.0, config_detail::Bound::Above, s.packet_rate);
  if (s.packet_rate > 100.0) map.fail("packet_rate", "must be at most 100 Hz");
  config_detail::read_number(map, "half_duration", 0.0, config_detail::Bound::Above, s.half_duration);
  if (s.half_duration > 32767.0) map.fail("half_duration", "must fit secsRemaining (at most 32767 s)");
  if (!map.has("events")) map.fail("events", "is missing (a script without events does nothing)");
  const YAML::Node events = map.value("events");
  if (!events.IsSequence()) map.fail("events", "must be a list, got " + config_detail::describe(events));
  bool penalized = false;
  double previous_t = 0.0;
  for (std::size_t k = 0; k < events.size(); ++k) {
    const YamlMap e(events[k], path, "events[" + std::to_string(k) + "]");
    s.events.push_back(read_event(e, previous_t, penalized));
    previous_t = s.events.back().t;
  }
  return s;
}

}  // namespace ilm

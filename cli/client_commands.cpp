// kenka join and kenka bot: clients of a match host over DDS.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <memory>
#include <sstream>
#include <thread>

#include "cli/args.hpp"
#include "cli/atomic_file.hpp"
#include "cli/commands.hpp"
#include "cli/json_out.hpp"
#include "cli/rejoin_file.hpp"
#include "cli/trust_options.hpp"
#include "client/force_loop.hpp"
#include "client/haptic_player.hpp"
#include "client/match_client.hpp"
#include "client/play_loop.hpp"
#include "client/view/player_view.hpp"
#include "client/view/view_feed.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/bots.hpp"
#include "kenka/haptics/device.hpp"
#include "kenka/kite_design.hpp"
#include "kenka/percentile.hpp"
#include "kenka/replay.hpp"
#include "kenka/scenario.hpp"
#include "protocol/dds_util.hpp"

namespace kenka::cli {

namespace {

const char* kJoinHelp =
    "usage: kenka join [options]\n"
    "\n"
    "Joins a match hosted by `kenka host` as a player, flies your kite with your device and prints\n"
    "the match's events, your kite and the pull on your hand once a second, and a summary at the\n"
    "end (with --json, one JSON object), with the force loop's: servo rate and period, the largest\n"
    "force sent, the clamp and how often each safety limit acted.\n"
    "\n"
    "Your view: open the address it prints (`your view: http://127.0.0.1:8090/`) in a browser to\n"
    "see your kite from behind your hand (keys 1-3: chase, eye, orbit), with the pull on your\n"
    "line against its breaking load, line out, the wind, the height, the other kites by name and\n"
    "colour, the score, the events and the clock; after the end the result stays a minute.\n"
    "The view is not authenticated: give --view a LAN address (0.0.0.0:PORT) only where you trust\n"
    "everyone who can reach that port.\n"
    "\n"
    "The device moves your hand (its workspace mapped about your shoulder) and displays the pull\n"
    "of your line, beta_F times its tension, from a 1 kHz servo loop: clamped to the device's\n"
    "continuous force, changing at most 1/25 of it a millisecond, starting softly, and falling\n"
    "to zero within 100 ms when the host goes quiet or your line is cut.\n"
    "\n"
    "options:\n"
    "  --match ID        the match to join (default: the only one announced)\n"
    "  --any             the match with a free slot that starts soonest (kenka list shows them)\n"
    "  --label L         with --any: only matches of this label (casual, ranked, duel, ...)\n"
    "  --name NAME       your name (default player)\n"
    "  --kite NAME|FILE  fly a kite of your own: a design of the asset folder, or a .kite file\n"
    "                    (with its texture beside it, as `kenka kite from-image` writes it); it\n"
    "                    goes to the host, which takes it only in the lobby and only within the\n"
    "                    game's limits (3 m, 1 kg, 64 outline points, a picture of 1 MB and\n"
    "                    1024 x 1024 px) and says why not. Default: the slot's kite"
    "  --view HOST:PORT  where to serve your view (default 127.0.0.1:8090; where that port is\n"
    "                    taken, the next free one of the 20 after it, and the line says which)\n"
    "  --view-size WxH   its picture (default 960x540)\n"
    "  --no-view         no view\n"
    "  --device KIND     sim (default): a simulated Omni held by a virtual hand that keeps\n"
    "                    the kite flying and feels the line; phantom: a PHANTOM (Omni, Touch)\n"
    "                    through OpenHaptics (libHD.so, loaded at run time); gamepad: the\n"
    "                    sticks move the stylus, buttons 1 and 2 reel (no force); keyboard:\n"
    "                    arrows, w and s move it 5 mm a press, o and i reel, space stops,\n"
    "                    c centres, q leaves (no force; needs a terminal); browser: the page of\n"
    "                    your view, with the keyboard's keys or a gamepad it sees (no force)\n"
    "  --gamepad PATH    the gamepad's joystick device (default /dev/input/js0)\n"
    "  --force-preset P  child, adult (default) or strong: the pull at the stylus per newton\n"
    "                    of line tension (0.006, 0.012, 0.018)\n"
    "  --force-scale B   that factor (beta_F) directly, 0 to 0.1\n"
    "  --reach G         workspace metres per metre of stylus (default 1; the match turns a\n"
    "                    workspace metre into 5 m of hand)\n"
    "  --reel-speed V    m/s of line the stylus buttons reel: front out, back in (default 1)\n"
    "  --legs KIND       auto (default): your body walks as a flier would, to launch and keep\n"
    "                    the kite up; still: it stands\n"
    "  --hd-library PATH the OpenHaptics HD library (default $KENKA_HD_LIBRARY, libHD.so)\n"
    "  --force-log FILE  every servo tick's force, and the fed tension, as CSV\n"
    "  --servo-priority N  the simulated device's servo thread: SCHED_FIFO priority 1-99\n"
    "                    (default 80, where the system allows), 0 for normal scheduling\n"
    "  --domain ID       DDS domain, 0..230 (default 0)\n"
    "  --input-lead MS   send each input MS ms before the host's tick that takes it (default 3;\n"
    "                    a tick or more: as soon as the snapshot before it has come). Less\n"
    "                    latency, but too little for the network and this machine and inputs\n"
    "                    miss their tick: every two misses in a second add 0.5 ms to the\n"
    "                    lead (up to a tick), a second without one takes 0.25 ms off again\n"
    "  --rejoin MATCH    take your kite in MATCH back after a lost connection: this proves you\n"
    "                    hold the key you joined with, which join keeps (mode 0600) in\n"
    "                    $XDG_STATE_HOME/kenka/ (else ~/.local/state/kenka/); a client of\n"
    "                    yours still playing it is told it was taken over, and leaves\n"
    "  --host-key FP     join only the host whose key has this fingerprint (printed by the\n"
    "                    host and by every client when it joins)\n"
    "  --secure FOLDER   secure mode (DDS Security): the identity folder you were given\n"
    "                    (`kenka certs issue AUTHORITY NAME --role player`)\n"
    "  --leave-after S   leave after S seconds (default: stay to the end)\n"
    "  --timeout S       how long to look for the match (default 10)\n"
    "  --json            the summary as one JSON object\n"
    "  --assets DIR      asset folder (must match the host's; default $KENKA_ASSETS)\n"
    "\n"
    "Exit status: 0 played to the end (or left), 1 the match could not be found or joined, or\n"
    "the device could not be opened, 2 bad arguments, 3 the host went away (no word from it for\n"
    "3 s), 4 your kite was taken over by a rejoin with your key from another process.\n";

const char* kBotHelp =
    "usage: kenka bot [options]\n"
    "\n"
    "A bot player in its own process: joins a match over DDS exactly as a person does and plays\n"
    "it with one of the core's bot controllers, seeing only what the snapshots show.\n"
    "\n"
    "options:\n"
    "  --match ID      the match to join (default: the only one announced)\n"
    "  --any           the match with a free slot that starts soonest; --label L: of that label\n"
    "  --kind KIND     flier (default: keeps its kite steady), fighter (crosses an opponent's\n"
    "                  line and saws at it), chaos (random valid inputs)\n"
    "  --name NAME     default: the kind\n"
    "  --kite NAME|FILE  fly a kite of its own (see kenka join --help)\n"
    "  --seed N        the chaos bot's seed (default 1)\n"
    "  --device sim    play through the haptic path: the bot's hand commands move a simulated\n"
    "                  Omni, whose stylus (pushed by the line's pull) gives the inputs; the\n"
    "                  summary then has the force loop's figures (see kenka join --help)\n"
    "  --force-scale B beta_F for it (default 0.012, the adult preset)\n"
    "  --domain ID     DDS domain, 0..230 (default 0)\n"
    "  --input-lead MS send each input MS ms before the host's tick that takes it (default 3;\n"
    "                  see kenka join --help)\n"
    "  --leave-after S leave after S seconds (default: stay to the end)\n"
    "  --timeout S     how long to look for the match (default 10)\n"
    "  --host-key FP   join only the host whose key has this fingerprint\n"
    "  --secure FOLDER secure mode: the bot's identity folder (kenka certs issue --role player)\n"
    "  --json          the summary as one JSON object\n"
    "  --assets DIR    asset folder (must match the host's)\n"
    "\n"
    "Exit status: 0 played to the end, 1 the match could not be found or joined, 2 bad arguments,\n"
    "3 the host went away.\n";

std::atomic<bool> g_stop{false};
extern "C" void on_client_signal(int) {
  g_stop.store(true);
}

const char* kind_text(kenka_net_EventKind k) {
  switch (k) {
    case kenka_net_START:
      return "start";
    case kenka_net_CONTACT:
      return "contact";
    case kenka_net_CUT:
      return "cut";
    case kenka_net_KITE_DOWN:
      return "down";
    case kenka_net_END:
      return "end";
    case kenka_net_JOINED:
      return "joined";
    case kenka_net_LEFT:
      return "left";
    case kenka_net_RESTART:
      return "closing";
    case kenka_net_TAKEN_OVER:
      return "taken over";
  }
  return "?";
}

// The keys (or buttons) of a device without force, said when it joins.
const char* key_help(const std::string& device) {
  if (device == "browser")
    return "the page at your view's address is your device: its keys (arrows, w, s, o, i, space, c as the keyboard "
           "device's) or a gamepad it sees; only the first page open controls your kite";
  if (device == "keyboard")
    return "keys: arrows move your hand left, right, forward and back (5 mm a press), w and s raise and lower "
           "it, o lets line out, i reels in, space stops the reel, c centres the hand, q leaves the match";
  return "gamepad: the left stick places your hand left, right, forward and back in its box, the right stick "
         "up raises it, button 1 lets line out and button 2 reels in while held; Ctrl-C leaves the match";
}

// The player's view in a browser (client/view/): on for a person, off for a bot.
struct ViewChoice {
  bool on = false;
  client::PlayerViewSettings set;
};

// The player's view, fed from the play loop: the world each frame, the last events, and whose
// line touches the player's (a contact event names it; it holds for 1.5 s).
struct ViewFeeder {
  std::unique_ptr<client::PlayerView> view;
  std::deque<std::string> events;
  std::string touching, result;
  double touching_until_s = -1.0;
  double reel_rate_m_s = 0.0;
  std::chrono::steady_clock::time_point last_shown{};
  double period_s = 1.0 / 60.0;
  std::uint64_t generation = 0;  // of the client's world, as the view has it

  void event(const client::MatchClient& c, const client::ClientEvent& e, const std::string& line) {
    if (!view) return;
    events.push_back(line);
    while (events.size() > 5) events.pop_front();
    const int me = c.player();
    if (e.kind == kenka_net_CONTACT && (e.player == me || e.other == me)) {
      const int other = e.player == me ? e.other : e.player;
      const auto& players = c.world().config().players;
      touching = other >= 0 && other < static_cast<int>(players.size()) ? players[other].name : "another line";
      touching_until_s = static_cast<double>(e.tick) * c.world().model().dt_s + 1.5;
    }
    if (e.kind == kenka_net_END) result = e.text;
  }
  void update(const client::MatchClient& c) {
    if (!view) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_shown).count() < period_s) return;
    last_shown = now;
    const client::WorldView& w = c.world();
    if (c.world_generation() != generation) {  // a player's own kite, or a picture, came
      generation = c.world_generation();
      view->set_match(w.config(), w.model());
    }
    const int me = c.player();
    const Vec3 ws =
        me >= 0 && me < static_cast<int>(w.state().players.size()) ? w.state().players[me].workspace_m : Vec3::Zero();
    const double t = static_cast<double>(w.state().tick) * w.model().dt_s;
    for (int i = 0; i < static_cast<int>(w.config().players.size()); ++i)
      view->name_player(i, w.config().players[i].name);
    client::ViewFacts facts = client::view_facts(c, events, t <= touching_until_s ? touching : "", reel_rate_m_s);
    facts.result = result;
    facts.workspace_m = ws;
    view->show(client::view_state(w, me, c.display_tick(), ws), facts);
  }
  // After the end: the result stays up while a page shows it, for at most a minute.
  void linger(const client::MatchClient& c, bool json) {
    if (!view || !view->watched()) return;
    last_shown = {};
    update(c);
    if (!json) {
      std::printf("the result stays on your view until you close it, a minute at most (Ctrl-C leaves now)\n");
      std::fflush(stdout);
    }
    const auto t0 = std::chrono::steady_clock::now();
    while (view->watched() && !g_stop.load() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
};

// --kite NAME|FILE: the design and its picture, read here so that a file that will not load is
// said before a slot is asked for; whether the match allows it is the host's to say.
bool own_kite(const std::string& ref, client::ClientSettings& cs, const char* who) {
  const bool file = ref.find('/') != std::string::npos || (ref.size() > 5 && ref.ends_with(".kite"));
  if (!file && !is_asset_name(ref)) {
    std::fprintf(stderr, "kenka %s: --kite: '%s' is neither a design's name nor a .kite file\n", who, ref.c_str());
    return false;
  }
  try {
    const SharedKite k = load_shared_kite(file ? ref : asset_path("kites", ref, ".kite"));
    cs.kite_name = k.name;
    cs.kite_design = k.text;
    cs.kite_picture = k.picture;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka %s: --kite: %s\n", who, e.what());
    return false;
  }
  return true;
}

// The haptic path (client/haptic_player.hpp), and where its force log goes.
struct HapticChoice {
  bool on = false;  // false: no device (a bot's plain path)
  client::HapticSettings set;
  std::string force_log;
};

Json force_loop_json(const client::ForceLoopSummary& f, double transit_p50_ms, double transit_p99_ms) {
  Json j;
  j["servo_rate_hz"] = f.servo.rate_hz;
  j["period_mean_ms"] = f.servo.period_mean_ms;
  j["period_p99_ms"] = f.servo.period_p99_ms;
  j["period_max_ms"] = f.servo.period_max_ms;
  j["overruns"] = f.servo.overruns;
  j["realtime"] = f.servo.realtime;
  j["max_force_n"] = f.safety.max_force_n;
  j["clamp_n"] = f.clamp_n;
  j["force_scale"] = f.force_scale;
  j["coupling_n_m"] = f.coupling_stiffness_n_m;
  j["feeds"] = f.feeds;
  j["feed_transit_p50_ms"] = transit_p50_ms;
  j["feed_transit_p99_ms"] = transit_p99_ms;
  j["safety"] = Json{{"clamped", f.safety.clamped},
                     {"rate_limited", f.safety.rate_limited},
                     {"soft_start", f.safety.soft_start},
                     {"stale", f.safety.stale},
                     {"cut", f.safety.cut},
                     {"not_finite", f.safety.not_finite}};
  return j;
}

// `bot` decides the legs, the reel and (through the device, on the haptic path) the hand.
int run_client(const char* who, client::ClientSettings cs, BotKind bot, const BotSettings& bs, const HapticChoice& hc,
               const ViewChoice& vc, double leave_after_s, bool json) {
  std::signal(SIGINT, on_client_signal);
  std::signal(SIGTERM, on_client_signal);
  try {
    // The device first: a missing PHANTOM is said before a slot is taken.
    std::unique_ptr<client::HapticPlayer> haptic;
    if (hc.on) haptic = std::make_unique<client::HapticPlayer>(hc.set);
    net::use_loopback_config_unless_set();
    const AeroTable aero = AeroTable::load(asset_dir() + "/aero/flat_kite.aero");
    client::MatchClient client(cs, aero);
    client.join();
    // What a rejoin needs, for a person's client (a bot's process is its own and does not come
    // back).
    std::string saved;
    if (std::string(who) == "join") {
      try {
        RejoinRecord rec;
        rec.match = client.match_id();
        rec.name = cs.name;
        rec.host_key = client.host_key();
        rec.player = client.player();
        rec.incarnation = client.incarnation();
        rec.identity = client.identity();
        save_rejoin(rec);
        saved = rejoin_path(rec.match);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "kenka %s: %s; a rejoin will not be possible\n", who, e.what());
      }
    }
    if (!json) {
      std::printf("joined match %s as player %d (%s); host key %s\n", client.match_id().c_str(), client.player(),
                  cs.name.c_str(), client.host_key().c_str());
      if (!saved.empty())
        std::printf("to take your kite back after a lost connection: kenka join --rejoin %s\n",
                    client.match_id().c_str());
      std::fflush(stdout);
    }
    ViewFeeder feeder;
    if (vc.on) {
      try {
        feeder.view = std::make_unique<client::PlayerView>(vc.set, client.world().config(), client.world().model(),
                                                           client.player());
        feeder.period_s = 0.5 / vc.set.fps;
        if (haptic) feeder.view->set_browser(haptic->browser());
        if (!json) std::printf("your view: %s\n", feeder.view->url().c_str());
      } catch (const web::WebError& e) {
        if (haptic && haptic->browser()) {
          std::fprintf(stderr, "kenka %s: %s, and --device browser plays from the view\n", who, e.what());
          return 1;
        }
        std::fprintf(stderr, "kenka %s: %s; playing without the view\n", who, e.what());
      }
      std::fflush(stdout);
    }
    if (haptic) {
      haptic->start(client);
      if (!json) {
        const client::ForceLoopSettings& fs = haptic->loop_settings();
        if (haptic->device().displays_force())
          std::printf("device: %s; pull %.3f x tension, clamp %.2f N, coupling %.0f N/m\n",
                      haptic->device().name().c_str(), hc.set.force_scale, fs.safety.clamp_n,
                      fs.feel.coupling_stiffness_n_m);
        else
          std::printf("device: %s (moves your hand; it displays no force)\n%s\n", haptic->device().name().c_str(),
                      key_help(hc.set.device));
        std::fflush(stdout);
      }
    }
    const double dt = 1.0 / client.tick_hz();
    client::PlayHooks hooks;
    hooks.on_event = [&](const client::ClientEvent& e) {
      // The host's text names the kind itself where it says more than the kind ("cut alice's
      // line by bob"); a joined or left event's text is only the name or the reason.
      const std::string kind = kind_text(e.kind);
      const std::string text = e.text.rfind(kind, 0) == 0 ? e.text : kind + "  " + e.text;
      char when[32];
      std::snprintf(when, sizeof when, "%.1f s  ", e.tick * dt);
      feeder.event(client, e, when + text);
      if (json) return;
      std::printf("%7.2f s  %s\n", e.tick * dt, text.c_str());
      std::fflush(stdout);
    };
    hooks.on_second = [&](const client::MatchClient& c) {
      if (json || c.player() < 0) return;
      const net::KiteView k = c.world().kite_at(c.player(), c.display_tick());
      std::printf("          kite %.1f m up, %.1f m out; hand feels %.1f N", k.kite.z(), k.line_m,
                  c.haptic().valid ? c.haptic().tension_n : k.tension_n);
      if (haptic) {
        const haptics::DeviceReading r = haptic->loop().latest();
        std::printf("; stylus pulled %.2f N, at (%+.0f, %+.0f, %+.0f) mm", haptic->loop().displayed().norm(),
                    1e3 * r.position_m.x(), 1e3 * r.position_m.y(), 1e3 * r.position_m.z());
      }
      std::printf("\n");
      std::fflush(stdout);
    };
    hooks.on_update = [&](const client::MatchClient& c) {
      feeder.update(c);
      if (!haptic) return;
      haptic->update(c);
      if (haptic->device().wants_to_leave() && !g_stop.exchange(true) && !json) {
        std::printf("leaving the match (q)\n");
        std::fflush(stdout);
      }
    };
    const client::Controller controller = [&](const Model& m, const State& st, int p, std::uint64_t tick) {
      const PlayerInput want = bot_input(bot, m, st, p, bs);
      const PlayerInput in = haptic ? haptic->input(want, tick) : want;
      feeder.reel_rate_m_s = in.reel_rate_m_s;
      return in;
    };
    const client::PlaySummary s = client::play(client, controller, g_stop, hooks, leave_after_s);
    Json haptic_json;  // null without the haptic path
    if (haptic) {
      const client::ForceLoopSummary f = haptic->stop();
      const std::vector<double>& transit_ms = haptic->feed_transit_ms();
      haptic_json = force_loop_json(f, percentile(transit_ms, 0.5), percentile(transit_ms, 0.99));
      if (!hc.force_log.empty()) {
        std::ostringstream csv;
        csv << "t_s,feed_tick,feed_tension_n,force_n,wanted_n\n";
        char row[160];
        for (const client::ForceLogRow& w : haptic->loop().log()) {
          std::snprintf(row, sizeof row, "%.4f,%llu,%.4f,%.5f,%.5f\n", w.t_s,
                        static_cast<unsigned long long>(w.feed_tick), w.feed_tension_n, w.force_n, w.wanted_n);
          csv << row;
        }
        write_file_atomically(hc.force_log, csv.str());
      }
      if (!json && !haptic->device().displays_force()) {
        std::printf("device loop: %.1f Hz (period p99 %.2f ms, max %.2f ms)\n", f.servo.rate_hz, f.servo.period_p99_ms,
                    f.servo.period_max_ms);
      } else if (!json) {
        std::printf(
            "force loop: %.1f Hz (period p99 %.2f ms, max %.2f ms%s); largest force %.3f N of a %.2f N clamp; "
            "safety acted: clamp %llu, rate %llu, soft start %llu, stale feed %llu, cut %llu, NaN %llu ticks\n",
            f.servo.rate_hz, f.servo.period_p99_ms, f.servo.period_max_ms,
            f.servo.realtime ? ", real-time" : (", " + f.servo.realtime_note).c_str(), f.safety.max_force_n, f.clamp_n,
            static_cast<unsigned long long>(f.safety.clamped), static_cast<unsigned long long>(f.safety.rate_limited),
            static_cast<unsigned long long>(f.safety.soft_start), static_cast<unsigned long long>(f.safety.stale),
            static_cast<unsigned long long>(f.safety.cut), static_cast<unsigned long long>(f.safety.not_finite));
      }
    }
    if (json) {
      Json j;
      j["match"] = client.match_id();
      j["player"] = client.player();
      j["why_over"] = s.why_over;
      j["seconds"] = s.seconds;
      j["snapshots"] = s.snapshots;
      j["rejected_snapshots"] = s.rejected_snapshots;
      j["inputs_sent"] = s.inputs_sent;
      j["events"] = s.events;
      j["latency_p50_ms"] = s.latency_p50_ms;
      j["latency_p99_ms"] = s.latency_p99_ms;
      j["latency_max_ms"] = s.latency_max_ms;
      j["late_inputs"] = s.late_inputs;
      j["input_lead_ms"] = s.input_lead_ms;
      j["snapshot_bytes_per_s"] = s.snapshot_bytes_per_s;
      j["haptic_bytes_per_s"] = s.haptic_bytes_per_s;
      j["score"] = s.final_score;
      j["kite_down"] = s.kite_down;
      j["host_key"] = client.host_key();
      j["host_gone"] = client.host_gone();
      j["taken_over"] = client.taken_over();
      j["join_s"] = client.join_s();
      j["first_snapshot_s"] = client.first_snapshot_s();
      j["kite"] = Json{{"offer_bytes", client.offer_bytes()},
                       {"pictures_received", client.pictures()},
                       {"picture_bytes", client.picture_bytes()}};
      j["dropped"] = Json{{"foreign", client.dropped().foreign},
                          {"forged", client.dropped().forged},
                          {"feeds", client.dropped().feeds},
                          {"rival_announcements", client.dropped().rival_announcements}};
      if (!haptic_json.is_null()) j["force_loop"] = haptic_json;
      if (feeder.view) {
        const web::StreamStats st = feeder.view->stream_stats();
        j["view"] = Json{{"url", feeder.view->url()},
                         {"frames", feeder.view->frames_drawn()},
                         {"draw_p50_ms", percentile(feeder.view->draw_ms(), 0.5)},
                         {"draw_p99_ms", percentile(feeder.view->draw_ms(), 0.99)},
                         {"encode_p50_ms", percentile(feeder.view->encode_ms(), 0.5)},
                         {"frames_sent", st.frames_sent},
                         {"frames_skipped", st.frames_skipped},
                         {"pages", st.viewers_total},
                         {"messages_in", st.messages_in},
                         {"messages_dropped", st.messages_dropped}};
      }
      print_json(j);
    } else {
      std::printf(
          "%s: %s after %.1f s; %llu snapshots (%.1f kB/s, %.1f kB/s with the haptic feed), input to snapshot "
          "%.1f ms p50, %.1f ms p99 (inputs sent %.1f ms ahead of their ticks, %llu late); "
          "score %.1f%s\n",
          who, s.why_over.c_str(), s.seconds, static_cast<unsigned long long>(s.snapshots),
          s.snapshot_bytes_per_s / 1000.0, (s.snapshot_bytes_per_s + s.haptic_bytes_per_s) / 1000.0, s.latency_p50_ms,
          s.latency_p99_ms, s.input_lead_ms, static_cast<unsigned long long>(s.late_inputs), s.final_score,
          s.kite_down ? " (kite down)" : "");
    }
    feeder.linger(client, json);
    if (client.taken_over()) {
      std::fprintf(stderr, "kenka %s: %s\n", who, client.why_over().c_str());
      return 4;
    }
    if (client.host_gone()) {
      std::fprintf(stderr, "kenka %s: %s\n", who, client.why_over().c_str());
      return 3;
    }
    return 0;
  } catch (const haptics::DeviceError& e) {
    std::fprintf(stderr, "kenka %s: --device %s: %s\n", who, hc.set.device.c_str(), e.what());
    return 1;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka %s: %s\n", who, e.what());
    return 1;
  } catch (const ReplayError& e) {
    std::fprintf(stderr, "kenka %s: the host's match config: %s\n", who, e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka %s: %s\n", who, e.what());
    return 1;
  }
}

void common(const Args& a, client::ClientSettings& cs) {
  if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
  cs.match_id = a.str("match", "");
  cs.any = a.has("any");
  cs.label = a.str("label", "");
  if (cs.any && a.has("match")) throw UsageError("--any and --match: choose one");
  if (a.has("label") && !cs.any) throw UsageError("--label chooses among matches with --any");
  if (cs.any && a.has("rejoin")) throw UsageError("--any and --rejoin: a rejoin names its match");
  cs.domain = static_cast<int>(a.integer_in("domain", 0, 0, 230));
  cs.find_timeout_s = a.num("timeout", 10.0);
  if (!(cs.find_timeout_s > 0.0 && cs.find_timeout_s <= 600.0)) throw UsageError("--timeout must be in (0, 600] s");
  read_trust_options(a, cs);
  const double lead_ms = a.num("input-lead", 1e3 * cs.input_lead_s);
  if (!(lead_ms >= 0.5 && lead_ms <= 1000.0)) throw UsageError("--input-lead must be 0.5 to 1000 ms");
  cs.input_lead_s = 1e-3 * lead_ms;
}

}  // namespace

int join_command(const std::vector<std::string>& argv) {
  client::ClientSettings cs;
  HapticChoice hc;
  ViewChoice vc;
  double leave = 0.0;
  bool json = false;
  try {
    Args a(argv, {"match",   "name",       "device",       "domain",         "rejoin",  "leave-after",
                  "timeout", "assets",     "force-preset", "force-scale",    "reach",   "reel-speed",
                  "legs",    "hd-library", "force-log",    "servo-priority", "gamepad", "input-lead",
                  "view",    "view-size",  "host-key",     "secure",         "kite",    "label"},
           {"json", "help", "no-view", "any"});
    if (a.has("help")) {
      std::fputs(kJoinHelp, stdout);
      return 0;
    }
    common(a, cs);
    vc.on = !a.has("no-view");
    if (a.has("no-view") && (a.has("view") || a.has("view-size")))
      throw UsageError("--no-view and --view or --view-size: one or the other");
    vc.set.address = a.str("view", vc.set.address);
    {
      const auto colon = vc.set.address.rfind(':');
      char* end = nullptr;
      const std::string port = colon == std::string::npos ? "" : vc.set.address.substr(colon + 1);
      const long p = std::strtol(port.c_str(), &end, 10);
      if (colon == std::string::npos || colon == 0 || port.empty() || *end != '\0' || p < 1 || p > 65535)
        throw UsageError("--view wants HOST:PORT, e.g. 127.0.0.1:8090 (0.0.0.0:PORT for the LAN)");
    }
    if (a.has("view-size")) {
      if (!parse_size(a.str("view-size", ""), vc.set.width, vc.set.height))
        throw UsageError("--view-size wants WxH, e.g. 960x540");
      if (vc.set.width < 160 || vc.set.height < 90 || vc.set.width > 3840 || vc.set.height > 2160 || vc.set.width % 2 ||
          vc.set.height % 2)
        throw UsageError("--view-size must be even, 160x90 to 3840x2160");
    }
    cs.name = a.str("name", "player");
    cs.kind = "player";
    if (a.has("kite")) {
      if (a.has("rejoin")) throw UsageError("--kite and --rejoin: a rejoin takes back the kite you flew");
      if (!own_kite(a.str("kite", ""), cs, "join")) return 2;
    }
    hc.on = true;
    hc.set.device = a.str("device", "sim");
    if (hc.set.device != "sim" && hc.set.device != "phantom" && hc.set.device != "gamepad" &&
        hc.set.device != "keyboard" && hc.set.device != "browser")
      throw UsageError("--device: unknown device '" + hc.set.device + "' (sim, phantom, gamepad, keyboard, browser)");
    if (hc.set.device == "browser" && !vc.on)
      throw UsageError("--device browser plays from the view: not with --no-view");
    hc.set.gamepad = a.str("gamepad", hc.set.gamepad);
    if (a.has("force-preset") && a.has("force-scale"))
      throw UsageError("--force-preset and --force-scale: one or the other");
    const std::string preset = a.str("force-preset", "adult");
    if (!client::force_preset(preset, hc.set.force_scale))
      throw UsageError("--force-preset: unknown preset '" + preset + "' (child, adult, strong)");
    hc.set.force_scale = a.num("force-scale", hc.set.force_scale);
    if (!(hc.set.force_scale >= 0.0 && hc.set.force_scale <= 0.1)) throw UsageError("--force-scale must be 0 to 0.1");
    hc.set.reach = a.num("reach", 1.0);
    if (!(hc.set.reach >= 0.2 && hc.set.reach <= 10.0)) throw UsageError("--reach must be 0.2 to 10");
    hc.set.reel_speed_m_s = a.num("reel-speed", 1.0);
    if (!(hc.set.reel_speed_m_s > 0.0 && hc.set.reel_speed_m_s <= 5.0))
      throw UsageError("--reel-speed must be in (0, 5] m/s");
    const std::string legs = a.str("legs", "auto");
    if (legs != "auto" && legs != "still") throw UsageError("--legs: auto or still, not '" + legs + "'");
    hc.set.legs_auto = legs == "auto";
    hc.set.hd_library = a.str("hd-library", "");
    hc.force_log = a.str("force-log", "");
    hc.set.servo_priority = static_cast<int>(a.integer_in("servo-priority", 80, 0, 99));
    if (!hc.force_log.empty()) require_writable("force-log", hc.force_log);
    hc.set.keep_log = !hc.force_log.empty();
    if (a.has("rejoin")) {
      const std::string m = a.str("rejoin", "");
      if (m.empty() || m.find(':') != std::string::npos)
        throw UsageError("--rejoin wants the match's id (kenka join --rejoin MATCH), as printed when you joined");
      if (a.has("match") && cs.match_id != m) throw UsageError("--rejoin " + m + " and --match " + cs.match_id);
      RejoinRecord rec;
      try {
        rec = load_rejoin(m);
      } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "kenka join: --rejoin: %s\n", e.what());
        return 1;
      }
      cs.match_id = m;
      cs.rejoin_player = rec.player;
      cs.identity = rec.identity;
      cs.has_identity = true;
      if (!a.has("name")) cs.name = rec.name;
      // The host that knows this key: one that restarted since has forgotten the player.
      if (!a.has("host-key")) cs.host_key = rec.host_key;
    }
    leave = a.num("leave-after", 0.0);
    json = a.has("json");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka join: %s\n", e.what());
    return 2;
  }
  // The legs, and the simulated hand's aim, are the flier's judgement: hold the stylus at the
  // workspace's centre and walk to keep the kite up.
  return run_client("join", cs, BotKind::Flier, BotSettings{}, hc, vc, leave, json);
}

int bot_command(const std::vector<std::string>& argv) {
  client::ClientSettings cs;
  HapticChoice hc;
  double leave = 0.0;
  bool json = false;
  BotKind kind = BotKind::Flier;
  BotSettings bs;
  try {
    Args a(argv,
           {"match", "kind", "name", "seed", "domain", "leave-after", "timeout", "assets", "device", "force-scale",
            "input-lead", "host-key", "secure", "kite", "label"},
           {"json", "help", "any"});
    if (a.has("help")) {
      std::fputs(kBotHelp, stdout);
      return 0;
    }
    common(a, cs);
    const std::string k = a.str("kind", "flier");
    if (!parse_bot_kind(k, kind)) throw UsageError("--kind: unknown bot '" + k + "' (flier, fighter, chaos)");
    cs.name = a.str("name", k);
    cs.kind = "bot";
    if (a.has("kite") && !own_kite(a.str("kite", ""), cs, "bot")) return 2;
    bs.seed = static_cast<std::uint64_t>(a.integer_at_least("seed", 1, 0));
    hc.set.device = a.str("device", "");
    if (!hc.set.device.empty() && hc.set.device != "sim")
      throw UsageError("--device: a bot plays through sim only, not '" + hc.set.device + "'");
    hc.on = !hc.set.device.empty();
    hc.set.force_scale = a.num("force-scale", 0.012);
    if (!(hc.set.force_scale >= 0.0 && hc.set.force_scale <= 0.1)) throw UsageError("--force-scale must be 0 to 0.1");
    leave = a.num("leave-after", 0.0);
    json = a.has("json");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka bot: %s\n", e.what());
    return 2;
  }
  return run_client("bot", cs, kind, bs, hc, ViewChoice{}, leave, json);
}

}  // namespace kenka::cli

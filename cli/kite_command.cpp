// `kenka kite`: making your own kite (issue #35). `from-image` turns a drawing or a photo into
// a design and its texture (studio/from_image.hpp); `tune` finds its bridle and tails by
// flying it (studio/kite_tune.hpp).
#include <unistd.h>

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/atomic_file.hpp"
#include "cli/commands.hpp"
#include "cli/json_out.hpp"
#include "kenka/aero_table.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/scenario.hpp"
#include "studio/from_image.hpp"
#include "studio/kite_tune.hpp"

namespace kenka::cli {

namespace {

const char* kHelp =
    "usage: kenka kite <action> [options]\n"
    "\n"
    "Make your own kite.\n"
    "\n"
    "actions:\n"
    "  from-image DRAWING --out my.kite   a design from a drawing or a photo (PNG or JPEG)\n"
    "  tune my.kite [--wind 4..10]        where the bridle and the tails make it fly\n"
    "\n"
    "Run `kenka kite from-image --help` or `kenka kite tune --help` for their options.\n";

const char* kTuneHelp =
    "usage: kenka kite tune my.kite [--wind 4..10] [--out tuned.kite] [--json]\n"
    "\n"
    "Finds where the bridle knot (how far up the sail, how far out) and the tails make a design\n"
    "fly, by short flights of the simulation on the machine's threads: a coarse grid of knots\n"
    "(11 heights, 8 distances out) with each choice of tails (the design's own; none; one or\n"
    "two as long as the kite is tall, or twice that), then a finer grid about the best. Each\n"
    "candidate is flown at the winds of the range (the middle one first: a kite that falls\n"
    "there is not flown at the others) and judged as `kenka fly` judges: it settles, wags,\n"
    "loops (turns faster than 1.5 rad/s), drifts across the wind (more than 30 deg off it) or\n"
    "falls (down). Prints the flight envelope of the design as it was and as tuned: at each\n"
    "wind, how it flies, its elevation and the line's tension. Writes the tuned design: the\n"
    "same file with its bridle and tail records replaced and its name the --out file's (its\n"
    "texture copied beside it where that is another folder).\n"
    "\n"
    "options:\n"
    "  --wind LO..HI      the wind range in m/s, within 1..30, or one speed (default 4..10)\n"
    "  --winds N          how many speeds over the range, 1..9 (default 5)\n"
    "  --seconds S        each flight, 5..120 (default 30, as `kenka fly`)\n"
    "  --out FILE         where to write the tuned design (default NAME-tuned.kite beside it)\n"
    "  --no-tails         keep the design's tails as they are\n"
    "  --threads N        flights at once, 1..64 (default: the machine's threads)\n"
    "  --json             print the result as one JSON object\n"
    "  --assets DIR       asset folder (default $KENKA_ASSETS or the source tree's assets/)\n"
    "\n"
    "Exit status: 0 tuned and written, 1 it flies nowhere in the range (the nearest miss is\n"
    "shown; nothing is written), 2 bad arguments or kite file.\n";

const char* kFromImageHelp =
    "usage: kenka kite from-image DRAWING.png --out my.kite [options]\n"
    "\n"
    "Turns a drawing or a photo of a kite into a design that `kenka fly --kite my.kite` flies:\n"
    "  - the sail is the picture's alpha channel where it has one; otherwise what differs from\n"
    "    the colour of the picture's border (a drawing on plain paper: an outline drawn in lines\n"
    "    is filled, a painted sail is taken as painted);\n"
    "  - the outline is the sail's outer contour, simplified to --tolerance-cm at the kite's\n"
    "    size and to at most 64 points, scaled to --height;\n"
    "  - spars by the kite maker's rule: a spine on the axis of symmetry where there is one and\n"
    "    a bowed cross spar at the widest chord, sized from the sail's area (assets/kites/\n"
    "    README.md); washi for the sail; the bridle knot on the axis at 0.65 of the height;\n"
    "  - the picture, cropped to the outline, becomes the sail's texture: my.png beside\n"
    "    my.kite, drawn on the sail by `replay render`, `spectate` and the player's view.\n"
    "Both files are written atomically; a picture that cannot be a kite writes nothing.\n"
    "\n"
    "options:\n"
    "  --out FILE         the design to write (required; the texture goes beside it as .png)\n"
    "  --height M         the kite's height, 0.05..10 (default 1.2)\n"
    "  --name NAME        the design's name (default the --out file's, my for my.kite)\n"
    "  --spars RULE       auto (spine where symmetric, bowed cross spar), cross (spine and\n"
    "                     cross spar always), none (default auto)\n"
    "  --tails N          ribbon tails along the bottom, 0..16, each as long as the kite\n"
    "                     (default 0)\n"
    "  --tolerance-cm C   how far the outline may stray from the drawing, 0.1..20 (default 1)\n"
    "  --no-texture       write no texture (the sail is drawn as plain washi)\n"
    "  --json             print what was made as one JSON object\n"
    "\n"
    "Exit status: 0 written, 2 bad arguments or a picture that cannot be a kite: blank or one\n"
    "colour, no closed region, a kite touching the border, a sail with a hole through it, a\n"
    "picture over 40 megapixels or not a PNG or JPEG.\n";

int from_image(const std::vector<std::string>& argv) {
  std::vector<std::string> rest = argv;
  std::string picture_path;
  if (!rest.empty() && rest[0].rfind("--", 0) != 0) {
    picture_path = rest[0];
    rest.erase(rest.begin());
  }
  studio::FromImageOptions opt;
  std::string out_path;
  bool json = false, texture = true;
  try {
    Args a(rest, {"out", "height", "name", "spars", "tails", "tolerance-cm"}, {"json", "no-texture", "help"});
    if (a.has("help")) {
      std::fputs(kFromImageHelp, stdout);
      return 0;
    }
    if (picture_path.empty()) throw UsageError("which picture? (kenka kite from-image DRAWING.png --out my.kite)");
    if (!a.has("out")) throw UsageError("--out FILE is required: where to write the design");
    out_path = a.str("out", "");
    if (out_path.empty() || out_path == "-") throw UsageError("--out names a file (the texture goes beside it)");
    opt.height_m = a.num_in("height", 1.2, 0.05, 10.0, " m");
    opt.name = a.str("name", std::filesystem::path(out_path).stem().string());
    const std::string rule = a.str("spars", "auto");
    if (rule == "auto") {
      opt.spars = studio::SparRule::Auto;
    } else if (rule == "cross") {
      opt.spars = studio::SparRule::Cross;
    } else if (rule == "none") {
      opt.spars = studio::SparRule::None;
    } else {
      throw UsageError("--spars must be auto, cross or none, got '" + rule + "'");
    }
    opt.tails = static_cast<int>(a.integer_in("tails", 0, 0, 16));
    opt.tolerance_cm = a.num_in("tolerance-cm", 1.0, 0.1, 20.0, " cm");
    texture = !a.has("no-texture");
    json = a.has("json");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka kite from-image: %s\n", e.what());
    return 2;
  }
  const std::filesystem::path out(out_path);
  const std::filesystem::path png = std::filesystem::path(out).replace_extension(".png");
  if (texture) opt.texture_name = png.filename().string();
  studio::FromImageResult r;
  try {
    const cv::Mat picture = studio::read_picture(picture_path, /*quiet=*/true);
    r = studio::kite_from_image(picture, opt, picture_path);
  } catch (const studio::FromImageError& e) {
    std::fprintf(stderr, "kenka kite from-image: %s\n", e.what());
    return 2;
  }
  try {
    if (texture) {
      std::vector<unsigned char> bytes;
      if (!cv::imencode(".png", r.texture, bytes)) throw std::runtime_error("the texture does not encode as PNG");
      write_file_atomically(png.string(), std::string(bytes.begin(), bytes.end()));
    }
    write_file_atomically(out_path, r.kite_text);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka kite from-image: %s\n", e.what());
    return 1;
  }
  const KiteDesign& d = r.design;
  if (json) {
    print_json({{"design", out_path},
                {"texture", texture ? png.string() : ""},
                {"name", d.name},
                {"sail_from", r.sail_from},
                {"points", d.outline.size()},
                {"tolerance_cm", r.tolerance_cm},
                {"height_m", opt.height_m},
                {"width_m", r.width_m},
                {"area_m2", r.area_m2},
                {"symmetric", r.symmetric},
                {"mirror_iou", r.symmetry},
                {"spars", d.spars.size()},
                {"tails", d.tails.size()}});
  } else {
    std::printf("%s: kite '%s', %.2f x %.2f m, %.3f m^2\n", out_path.c_str(), d.name.c_str(), r.width_m, opt.height_m,
                r.area_m2);
    std::printf("  sail from        %s\n", r.sail_from.c_str());
    std::printf("  outline          %zu points within %.2f cm of the drawing\n", d.outline.size(), r.tolerance_cm);
    std::printf("  symmetric        %s (mirror IoU %.3f)\n", r.symmetric ? "yes" : "no", r.symmetry);
    std::string spars;
    for (const SparSpec& s : d.spars) spars += (spars.empty() ? "" : ", ") + s.name + (s.bows ? " (bows)" : "");
    std::printf("  spars            %s\n", spars.empty() ? "none" : spars.c_str());
    std::printf("  bridle           (%.2f, %.2f) m, %.2f m out\n", d.bridle.x(), d.bridle.y(), d.bridle_depth_m);
    std::printf("  tails            %zu\n", d.tails.size());
    if (texture) std::printf("  texture          %s (%dx%d)\n", png.c_str(), r.texture.cols, r.texture.rows);
    std::printf("next: kenka fly --kite %s\n", out_path.c_str());
  }
  return 0;
}

// "4..10" or "6": a range of wind speeds.
void parse_wind_range(const std::string& text, double& lo, double& hi) {
  const std::size_t dots = text.find("..");
  const auto number = [&](const std::string& t) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != t.size() || !std::isfinite(v))
      throw UsageError("--wind must be LO..HI or one speed in m/s, got '" + text + "'");
    return v;
  };
  lo = number(dots == std::string::npos ? text : text.substr(0, dots));
  hi = dots == std::string::npos ? lo : number(text.substr(dots + 2));
  if (!(lo >= 1.0 && hi <= 30.0 && lo <= hi))
    throw UsageError("--wind must lie within 1..30 m/s, low to high, got '" + text + "'");
}

Json envelope_json(const studio::Candidate& c) {
  Json winds = Json::array();
  for (const studio::WindResult& w : c.winds)
    winds.push_back({{"wind_m_s", w.wind_m_s},
                     {"flight", studio::verdict_name(w.verdict)},
                     {"elevation_deg", w.elevation_deg},
                     {"height_m", w.height_m},
                     {"tension_n", w.tension_n},
                     {"rate_rad_s", w.rate_rad_s},
                     {"azimuth_deg", w.azimuth_deg}});
  return {{"bridle_y", c.bridle_y},
          {"bridle_depth", c.bridle_depth},
          {"tails", c.tails},
          {"settles_in", c.settles},
          {"winds", winds}};
}

void print_envelope(const char* title, const studio::Candidate& c) {
  std::printf("%s: bridle knot at %.2f of the height, %.3f of it out, %d tail%s\n", title, c.bridle_y, c.bridle_depth,
              c.tails, c.tails == 1 ? "" : "s");
  for (const studio::WindResult& w : c.winds) {
    std::printf("  %5.1f m/s  %-22s", w.wind_m_s, studio::verdict_name(w.verdict));
    if (w.verdict != studio::FlightVerdict::Falls)
      std::printf(" elevation %5.1f deg, %5.1f m up, %6.2f N", w.elevation_deg, w.height_m, w.tension_n);
    if (w.verdict == studio::FlightVerdict::Wags || w.verdict == studio::FlightVerdict::Loops)
      std::printf(", turning at %.2f rad/s", w.rate_rad_s);
    if (w.verdict == studio::FlightVerdict::Drifts) std::printf(", %.0f deg off the wind", w.azimuth_deg);
    std::printf("\n");
  }
}

// The winds where it settles, as "LO..HI m/s" (or "nowhere").
std::string settles_over(const studio::Candidate& c) {
  double lo = 1e9, hi = -1e9;
  for (const studio::WindResult& w : c.winds)
    if (w.verdict == studio::FlightVerdict::Settles) lo = std::min(lo, w.wind_m_s), hi = std::max(hi, w.wind_m_s);
  if (lo > hi) return "nowhere in the range";
  char b[64];
  std::snprintf(b, sizeof b, lo == hi ? "at %.1f m/s" : "from %.1f to %.1f m/s", lo, hi);
  return b;
}

int tune(const std::vector<std::string>& argv) {
  std::vector<std::string> rest = argv;
  std::string kite_path;
  if (!rest.empty() && rest[0].rfind("--", 0) != 0) {
    kite_path = rest[0];
    rest.erase(rest.begin());
  }
  studio::TuneOptions opt;
  std::string out_path;
  bool json = false;
  KiteDesign design;
  std::string text;
  try {
    Args a(rest, {"wind", "winds", "seconds", "out", "threads", "assets"}, {"json", "no-tails", "help"});
    if (a.has("help")) {
      std::fputs(kTuneHelp, stdout);
      return 0;
    }
    if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
    if (kite_path.empty()) throw UsageError("which design? (kenka kite tune my.kite)");
    parse_wind_range(a.str("wind", "4..10"), opt.wind_lo_m_s, opt.wind_hi_m_s);
    opt.winds = static_cast<int>(a.integer_in("winds", 5, 1, 9));
    opt.seconds = a.num_in("seconds", 30.0, 5.0, 120.0, " s");
    opt.threads = static_cast<unsigned>(a.integer_in("threads", 0, 0, 64));
    opt.tune_tails = !a.has("no-tails");
    json = a.has("json");
    kite_path = resolve_kite_path(kite_path);
    design = load_kite_design(kite_path);
    std::ifstream in(kite_path, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const std::filesystem::path p(kite_path);
    out_path = a.str("out", (p.parent_path() / (p.stem().string() + "-tuned.kite")).string());
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka kite tune: %s\n", e.what());
    return 2;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka kite tune: %s\n", e.what());
    return 2;
  }
  const bool tty = ::isatty(2) != 0;
  const auto started = std::chrono::steady_clock::now();
  studio::TuneResult r;
  try {
    r = studio::tune_kite(design, AeroTable::load(asset_dir() + "/aero/flat_kite.aero"), opt,
                          [&](int done, int planned) {
                            if (tty) std::fprintf(stderr, "\r  flight %d of at most %d ", done, planned);
                          });
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "kenka kite tune: %s\n", e.what());
    return 2;
  }
  if (tty) std::fprintf(stderr, "\r%60s\r", "");
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::string written;
  if (r.flies) {
    const std::string tuned =
        studio::tuned_text(text, r.design, r.best, std::filesystem::path(out_path).stem().string());
    try {
      (void)parse_kite_design(tuned, out_path);  // what is written loads
      // The texture goes with the design where it moves to another folder.
      const auto folder = [](const std::string& file) {
        const std::filesystem::path dir = std::filesystem::path(file).parent_path();
        return std::filesystem::weakly_canonical(dir.empty() ? std::filesystem::path(".") : dir);
      };
      const std::filesystem::path to_dir = folder(out_path);
      if (!design.texture.empty() && folder(kite_path) != to_dir) {
        std::ifstream png(design.texture_path, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(png)), std::istreambuf_iterator<char>());
        if (!png.good() && !png.eof()) throw std::runtime_error(design.texture_path + ": cannot be read");
        std::filesystem::create_directories((to_dir / design.texture).parent_path());
        write_file_atomically((to_dir / design.texture).string(), bytes);
      }
      write_file_atomically(out_path, tuned);
      written = out_path;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kenka kite tune: %s\n", e.what());
      return 1;
    }
  }
  if (json) {
    print_json({{"design", kite_path},
                {"flies", r.flies},
                {"written", written},
                {"flights", r.flights},
                {"seconds_simulated", r.seconds_simulated},
                {"wall_s", wall_s},
                {"original", envelope_json(r.original)},
                {"tuned", envelope_json(r.best)}});
  } else {
    print_envelope("as it was", r.original);
    print_envelope(r.flies ? "tuned" : "the nearest miss", r.best);
    std::printf("%d flights (%.0f s of flight) in %.1f s\n", r.flights, r.seconds_simulated, wall_s);
    if (r.flies)
      std::printf("it settles %s; wrote %s\n", settles_over(r.best).c_str(), written.c_str());
    else
      std::printf("%s flies nowhere in %.1f..%.1f m/s: nothing written (the nearest miss above)\n", kite_path.c_str(),
                  opt.wind_lo_m_s, opt.wind_hi_m_s);
  }
  return r.flies ? 0 : 1;
}

}  // namespace

int kite_command(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    std::fputs(kHelp, argv.empty() ? stderr : stdout);
    return argv.empty() ? 2 : 0;
  }
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (argv[0] == "from-image") return from_image(rest);
  if (argv[0] == "tune") return tune(rest);
  std::fprintf(stderr, "kenka kite: unknown action '%s' (from-image, tune)\n", argv[0].c_str());
  return 2;
}

}  // namespace kenka::cli

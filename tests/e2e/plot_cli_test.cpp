// `pistongap plot` end to end on a short coarse run: every figure as a valid PNG of
// sensible size and an SVG whose text holds its title and units; the report; the VTU/PVD
// fields parse (XML) and hold the documented arrays; bad folders give clear errors.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "e2e/run_cli.hpp"

using pg::testing::baseline_case;
using pg::testing::quoted;
using pg::testing::read_file;
using pg::testing::run_cli;
using pg::testing::scratch_dir;

namespace fs = std::filesystem;

namespace {

struct Figure {
  const char* stem;
  const char* title;                 // the figure's title text (paper figure number)
  std::array<const char*, 2> units;  // unit strings its axis labels must carry
};

constexpr Figure kFigures[] = {
    {"fig07_chamber_pressure", "Chamber pressure (paper Fig. 7)", {"[MPa]", "[deg]"}},
    {"fig08a_gap_length",
     "Gap length and piston axial velocity (paper Fig. 8a)",
     {"[mm]", "[m/s]"}},
    {"fig08b_eccentricity_tilt",
     "Piston eccentricity and tilt (paper Fig. 8b)",
     {"[µm]", "[mrad]"}},
    {"fig08c_trajectories", "(paper Fig. 8c)", {"[µm]", "[deg]"}},
    {"fig09_forces_moments",
     "Film forces and moments on the piston (paper Fig. 9)",
     {"[N]", "[N m]"}},
    {"fig10_pressure_maps",
     "Film pressure on the unwrapped gap (paper Fig. 10)",
     {"[MPa]", "[mm]"}},
    {"fig11_moft_friction_power_leakage",
     "MOFT, friction, friction power and leakage (paper Fig. 11)",
     {"[W]", "[mL/min]"}},
    {"fig12_min_moft_maps", "(paper Fig. 12)", {"[µm]", "[MPa]"}},
};

std::uint32_t big_endian(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

void check_pngs(const fs::path& run_, const std::string& plot_out_) {
  for (const auto& f : kFigures) {
    const auto png = run_ / "figures" / (std::string(f.stem) + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    const std::string bytes = read_file(png);
    // PNG signature, then the IHDR chunk with width and height.
    ASSERT_GT(bytes.size(), 24u) << png;
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
    EXPECT_EQ(bytes.substr(12, 4), "IHDR") << png;
    const auto w = big_endian(bytes, 16);
    const auto h = big_endian(bytes, 20);
    // Sensible: readable on a screen and in a report (≥ 400 px), not runaway (≤ 4000 px);
    // a blank canvas compresses to a few kB, a drawn figure is well above 15 kB.
    EXPECT_GE(w, 400u) << png;
    EXPECT_LE(w, 4000u) << png;
    EXPECT_GE(h, 250u) << png;
    EXPECT_LE(h, 4000u) << png;
    EXPECT_GT(bytes.size(), 15000u) << png;
    EXPECT_NE(plot_out_.find(png.filename().string()), std::string::npos) << "not listed";
  }
}

void check_svgs(const fs::path& run_) {
  for (const auto& f : kFigures) {
    const auto svg = run_ / "figures" / (std::string(f.stem) + ".svg");
    const std::string text = read_file(svg);
    ASSERT_FALSE(text.empty()) << svg;
    EXPECT_NE(text.find("<svg"), std::string::npos) << svg;
    EXPECT_NE(text.find(f.title), std::string::npos) << svg << ": title " << f.title;
    for (const char* u : f.units) EXPECT_NE(text.find(u), std::string::npos) << svg << ": " << u;
  }
  // Every shaft-angle figure marks both strokes.
  const std::string fig11 = read_file(run_ / "figures" / "fig11_moft_friction_power_leakage.svg");
  EXPECT_NE(fig11.find("pumping stroke"), std::string::npos);
  EXPECT_NE(fig11.find("suction stroke"), std::string::npos);
}

void check_report(const fs::path& run_) {
  const std::string md = read_file(run_ / "report.md");
  const std::string html = read_file(run_ / "report.html");
  for (const char* s : {"Key results", "mean friction power", "Solver statistics", "film_solves",
                        "Periodic convergence", "mixed lubrication"}) {
    EXPECT_NE(md.find(s), std::string::npos) << s;
    EXPECT_NE(html.find(s), std::string::npos) << s;
  }
  for (const auto& f : kFigures) {
    EXPECT_NE(md.find(std::string("figures/") + f.stem + ".png"), std::string::npos) << f.stem;
    EXPECT_NE(html.find(std::string("figures/") + f.stem + ".png"), std::string::npos) << f.stem;
  }
}

void check_fields(const fs::path& run_) {
  const std::string cmd = "/usr/bin/python3 '" + std::string(PG_SOURCE_DIR) +
                          "/tests/e2e/check_vtk.py' " + quoted(run_) + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// The smallest value of a time-series column ("moft [m]"), read independently of the
// plotting package.
double column_min(const std::string& csv, const std::string& header) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::size_t index = 0;
  std::size_t found = std::string::npos;
  {
    std::istringstream cells(line);
    std::string cell;
    for (std::size_t i = 0; std::getline(cells, cell, ','); ++i) {
      if (cell == header) found = i;
    }
  }
  EXPECT_NE(found, std::string::npos) << header;
  index = found;
  double lowest = std::numeric_limits<double>::infinity();
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string cell;
    for (std::size_t i = 0; std::getline(cells, cell, ','); ++i) {
      if (i == index) lowest = std::min(lowest, std::stod(cell));
    }
  }
  return lowest;
}

void check_compare(const fs::path& dir, const fs::path& run) {
  // A second run that differs (a wider clearance), compared with the first.
  const auto wide = dir / "wide";
  const auto r = run_cli("run " + quoted(baseline_case()) +
                             " --set film.elements_circumferential=12 --set "
                             "film.elements_axial=8 --set 'dynamics.model=\"quasistatic\"' "
                             "--set 'bore.clearance=\"0.02 mm\"' --quiet --out " +
                             quoted(wide),
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = dir / "compare";
  const auto c = run_cli("compare " + quoted(run) + " " + quoted(wide) +
                             " --label 'c = 15 um' --label 'c = 20 um' --out " + quoted(out),
                         dir);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  for (const char* stem :
       {"compare_moft_friction_power_leakage", "compare_eccentricity_tilt", "compare_trajectories",
        "compare_forces_moments", "compare_film_extremes", "compare_min_moft_maps"}) {
    const std::string png = read_file(out / "figures" / (std::string(stem) + ".png"));
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << stem;
    // A drawn figure with two runs' lines is well above a blank canvas's few kB.
    EXPECT_GT(png.size(), 15000u) << stem;
    const std::string svg = read_file(out / "figures" / (std::string(stem) + ".svg"));
    if (std::string(stem) != "compare_min_moft_maps") {
      EXPECT_NE(svg.find("c = 15 um"), std::string::npos) << stem << ": no legend entry";
    }
    EXPECT_NE(c.out.find(std::string(stem) + ".png"), std::string::npos) << "not listed";
  }
  const std::string md = read_file(out / "compare.md");
  for (const char* s : {"| minimum MOFT | µm |", "| mean friction power | W |",
                        "| mean leakage | mL/min |", "c = 15 um", "c = 20 um"}) {
    EXPECT_NE(md.find(s), std::string::npos) << s;
  }
  const auto j = nlohmann::json::parse(read_file(out / "compare.json"));
  ASSERT_EQ(j["runs"].size(), 2u);
  const fs::path folders[2] = {run, wide};
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& m = j["runs"][k];
    const auto summary = nlohmann::json::parse(read_file(folders[k] / "summary.json"));
    // The time series is written with 10 significant digits: 1e-6 relative is far above
    // that rounding and far below any difference a comparison is read for.
    const double moft = column_min(read_file(folders[k] / "timeseries.csv"), "moft [m]");
    EXPECT_NEAR(m["moft_min_m"].get<double>(), moft, 1e-6 * std::abs(moft)) << k;
    const double leak = summary["mean_leakage"]["value"].get<double>();
    EXPECT_NEAR(m["leakage_mean_m3_s"].get<double>(), leak, 1e-6 * std::abs(leak)) << k;
    const double power = summary["mean_friction_power"]["value"].get<double>();
    EXPECT_NEAR(m["friction_power_mean_W"].get<double>(), power, 1e-6 * std::abs(power)) << k;
    EXPECT_EQ(m["status"], summary["status"]) << k;
  }
  // The two runs differ, and the table says so: a wider clearance leaks more.
  EXPECT_GT(j["runs"][1]["leakage_mean_m3_s"].get<double>(),
            1.2 * j["runs"][0]["leakage_mean_m3_s"].get<double>());
  // An existing comparison is not replaced without --overwrite, and stays whole.
  const std::string before = read_file(out / "compare.md");
  auto e = run_cli("compare " + quoted(run) + " " + quoted(wide) + " --out " + quoted(out), dir);
  EXPECT_EQ(e.exit_code, 3);
  EXPECT_NE(e.err.find("exists"), std::string::npos) << e.err;
  EXPECT_EQ(read_file(out / "compare.md"), before);
  // One folder, a folder that is not a run, a damaged run: exit 3, nothing written.
  e = run_cli("compare " + quoted(run) + " --out " + quoted(dir / "c1"), dir);
  EXPECT_EQ(e.exit_code, 3);
  EXPECT_NE(e.err.find("at least two"), std::string::npos) << e.err;
  fs::create_directories(dir / "not-a-run");
  e = run_cli(
      "compare " + quoted(run) + " " + quoted(dir / "not-a-run") + " --out " + quoted(dir / "c2"),
      dir);
  EXPECT_EQ(e.exit_code, 3);
  EXPECT_NE(e.err.find("not a run folder"), std::string::npos) << e.err;
  const auto damaged = dir / "damaged-wide";
  fs::copy(wide, damaged, fs::copy_options::recursive);
  std::string csv = read_file(damaged / "timeseries.csv");
  csv.insert(csv.find('\n') + 1, "x");
  pg::testing::write_file(damaged / "timeseries.csv", csv);
  e = run_cli("compare " + quoted(run) + " " + quoted(damaged) + " --out " + quoted(dir / "c3"),
              dir);
  EXPECT_EQ(e.exit_code, 3);
  EXPECT_NE(e.err.find("timeseries.csv: line 2"), std::string::npos) << e.err;
  EXPECT_EQ(e.err.find("Traceback"), std::string::npos) << e.err;
  for (const char* name : {"c1", "c2", "c3"}) EXPECT_FALSE(fs::exists(dir / name)) << name;
}

}  // namespace

// One test, so that the short run and its plots are made once (ctest runs each test in a
// process of its own).
TEST(PlotCli, RunFolderGetsFiguresReportAndParsableFields) {
  const auto dir = scratch_dir("plot-cli");
  const auto run = dir / "run";
  const auto r = run_cli("run " + quoted(baseline_case()) +
                             " --set film.elements_circumferential=12 --set "
                             "film.elements_axial=8 --set 'dynamics.model=\"quasistatic\"' "
                             "--quiet --out " +
                             quoted(run),
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto p = run_cli("plot " + quoted(run), dir);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  {
    SCOPED_TRACE("PNG files");
    check_pngs(run, p.out);
  }
  {
    SCOPED_TRACE("SVG text");
    check_svgs(run);
  }
  {
    SCOPED_TRACE("report");
    check_report(run);
  }
  {
    SCOPED_TRACE("VTU/PVD");
    check_fields(run);
  }
  {
    SCOPED_TRACE("a corrupted row of a real time series");
    const auto bad = dir / "corrupted";
    fs::create_directories(bad);
    fs::copy_file(run / "summary.json", bad / "summary.json");
    std::string csv = read_file(run / "timeseries.csv");
    std::size_t at = 0;
    for (int line = 1; line < 5; ++line) at = csv.find('\n', at) + 1;  // start of line 5
    csv.insert(at, "x");
    pg::testing::write_file(bad / "timeseries.csv", csv);
    const auto e = run_cli("plot " + quoted(bad), dir);
    EXPECT_EQ(e.exit_code, 3);
    EXPECT_NE(e.err.find("timeseries.csv: line 5"), std::string::npos) << e.err;
    EXPECT_FALSE(fs::exists(bad / "figures"));
  }
  // `plot` on a copy of the run folder (without its figures and report) changed by `change`.
  auto plot_altered = [&](const std::string& name,
                          const std::function<void(const fs::path&)>& change) {
    const auto copy = dir / name;
    fs::copy(run, copy, fs::copy_options::recursive);
    fs::remove_all(copy / "figures");
    fs::remove(copy / "report.md");
    change(copy);
    return run_cli("plot " + quoted(copy), dir);
  };
  // Issue 15, defect 14: damaged run folders are refused before any figure is drawn, with
  // exit 3 and no traceback.
  auto damaged = [&](const std::string& name, const std::function<void(const fs::path&)>& damage,
                     const std::string& expected) {
    SCOPED_TRACE(name);
    const auto bad = dir / name;
    const auto e = plot_altered(name, damage);
    EXPECT_EQ(e.exit_code, 3) << e.err;
    EXPECT_NE(e.err.find(expected), std::string::npos) << e.err;
    EXPECT_EQ(e.err.find("Traceback"), std::string::npos) << e.err;
    EXPECT_FALSE(fs::exists(bad / "figures")) << "figures drawn before the error";
    EXPECT_FALSE(fs::exists(bad / "report.md"));
  };
  damaged(
      "truncated-snapshot",
      [](const fs::path& d) {
        const std::string csv = read_file(d / "snapshots" / "film_90deg.csv");
        pg::testing::write_file(d / "snapshots" / "film_90deg.csv", csv.substr(0, csv.size() / 2));
      },
      "film_90deg.csv: line");
  damaged(
      "binary-timeseries",
      [](const fs::path& d) {
        pg::testing::write_file(d / "timeseries.csv", std::string("\x89PNG\r\n\x1a\n\xff\xfe", 10));
      },
      "timeseries.csv: not a text table");
  damaged(
      "directory-timeseries",
      [](const fs::path& d) {
        fs::remove(d / "timeseries.csv");
        fs::create_directories(d / "timeseries.csv");
      },
      "timeseries.csv: cannot read: Is a directory");
  damaged(
      "nan-summary",
      [](const fs::path& d) {
        std::string s = read_file(d / "summary.json");
        const auto at = s.find("\"wall_time_s\": ");
        s.replace(at, s.find('\n', at) - at, "\"wall_time_s\": NaN");
        pg::testing::write_file(d / "summary.json", s);
      },
      "summary.json: NaN is not a number");
  auto accepted = [&](const std::string& name, const std::function<void(const fs::path&)>& change) {
    SCOPED_TRACE(name);
    const auto e = plot_altered(name, change);
    EXPECT_EQ(e.exit_code, 0) << e.err;
  };
  // A snapshot file not listed in summary.json (left by another run) is never drawn.
  accepted("stale-snapshot", [](const fs::path& d) {
    std::string s = read_file(d / "summary.json");
    const auto at = s.find("\"label\": \"0deg\"");
    ASSERT_NE(at, std::string::npos);
    s.replace(at, 15, "\"label\": \"no_such\"");
    pg::testing::write_file(d / "summary.json", s);
    pg::testing::write_file(d / "snapshots" / "film_no_such.csv",
                            read_file(d / "snapshots" / "film_0deg.csv"));
    fs::remove(d / "snapshots" / "film_0deg.csv");
    pg::testing::write_file(d / "snapshots" / "film_0deg.csv", "garbage of another run\n");
  });
  // A snapshot whose film solve failed is listed with its error and has no files
  // (sim/recorder.cpp): the figures are drawn without it.
  accepted("failed-snapshot", [](const fs::path& d) {
    std::string s = read_file(d / "summary.json");
    const auto at = s.find("\"label\": \"min_moft\"");
    ASSERT_NE(at, std::string::npos);
    s.insert(at, "\"error\": \"coupled film solve did not converge\", ");
    pg::testing::write_file(d / "summary.json", s);
    for (const char* f :
         {"film_min_moft.csv", "film_min_moft_unwrapped.vtu", "film_min_moft_wrapped.vtu"}) {
      fs::remove(d / "snapshots" / f);
    }
  });
  {
    SCOPED_TRACE("pistongap compare");
    check_compare(dir, run);
  }
}

TEST(PlotCliErrors, MissingOrMalformedFoldersAreClearErrors) {
  const auto dir = scratch_dir("plot-errors");
  // No such folder.
  auto r = run_cli("plot " + quoted(dir / "nope"), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("no such folder"), std::string::npos) << r.err;
  // A folder that is not a result folder.
  fs::create_directories(dir / "empty");
  r = run_cli("plot " + quoted(dir / "empty"), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("neither a run folder"), std::string::npos) << r.err;
  // A malformed time series: the message names the file and the line; nothing is written.
  const auto bad = dir / "bad";
  fs::create_directories(bad);
  std::ofstream(bad / "summary.json") << R"({"status": "converged"})";
  std::ofstream(bad / "timeseries.csv") << "shaft_angle [deg],moft [m]\n0,1e-6\n0.5,oops\n";
  r = run_cli("plot " + quoted(bad), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("timeseries.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing column"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(bad / "figures"));
  EXPECT_FALSE(fs::exists(bad / "report.md"));
  // Malformed JSON names the file.
  std::ofstream(bad / "summary.json") << "{\"status\": ";
  r = run_cli("plot " + quoted(bad), dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("summary.json: malformed JSON"), std::string::npos) << r.err;
}

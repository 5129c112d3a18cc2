// The "optimize" job kind through runJob on the DLR 8-DOF model: small,
// quick problems whose optimum can be derived by hand (axis 8 alone moving:
// M = alpha I + M_L, the static estimate), the files, metrics, tables,
// figures and, for a load case, the load case JSON for a finite-element
// analysis.

#include "engine/jobs/optimize_job.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "engine/jobs/optimize_report.hpp"
#include "engine/jobs/report_markdown.hpp"
#include "engine/jobs/run.hpp"
#include "engine/project/project.hpp"
#include "tests/engine/jobs/job_test_support.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::jobNamed;

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kDeg = std::numbers::pi / 180.0;

// The DLR project with one load case and two small jobs, axis 8 alone
// moving: axis 8's torque, and the moment about the roll axis through axis
// 8's bearing (the drive torque without the motor's reflected inertia, which
// sits on the parent side of the cut). 5 s, not paper 000's 3 s: reaching
// full acceleration with the cabin's centre of mass level with the axis
// (90 deg away) and coming back to rest takes about 3.5 s at 130 deg/s^2; 20
// control points, since the B-spline's hull constraints on velocity are
// conservative with fewer.
Project smallDlrProject() {
  json doc = readJsonFile(test::sourceDir() / "projects" / "dlr_8dof.json");
  doc["load_cases"] = json::parse(R"([{"name": "roll_drive", "cut": "axis8", "component": "mz",
    "note": "moment about the roll axis"}])");
  doc["jobs"] = json::parse(R"([
    {"name": "worst axis8", "kind": "optimize", "objective": "axis8", "move": ["axis8"], "control_points": 20,
     "t_end": 5.0, "starts": 1},
    {"name": "bearing", "kind": "optimize", "objective": "load:roll_drive", "move": ["axis8"],
     "control_points": 20, "t_end": 5.0, "starts": 1, "signs": "positive"},
    {"name": "cut_short", "kind": "optimize", "objective": "axis8", "move": ["axis8"], "control_points": 20,
     "t_end": 5.0, "signs": "positive", "max_iterations": 2}])");
  return parseProject(doc, (test::sourceDir() / "projects" / "dlr_8dof.json").string(), test::sourceDir() / "projects");
}

std::vector<std::string> lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) out.push_back(cell);
  return out;
}

// Axis 8 of the DLR model by hand: what it turns (its own moving part and the
// cabin, about its z axis through the joint, plus the reflected drive
// inertia), and the largest gravity torque (the cabin's centre of mass is
// off the horizontal roll axis).
struct Axis8ByHand {
  double inertia, load, alpha;
  double estimate() const { return alpha * inertia + load; }
};
Axis8ByHand axis8ByHand(const Model& m) {
  const SerialAxis& axis = m.serial_axes[1];
  const auto about_z = [](const RigidBodyInertia& b) {
    return b.inertia(2, 2) + b.mass * (b.com.x() * b.com.x() + b.com.y() * b.com.y());
  };
  const double r = std::hypot(m.cabin.com.x(), m.cabin.com.y());
  return {about_z(axis.moving) + about_z(m.cabin) + axis.reflectedInertia(), m.cabin.mass * 9.81 * r,
          axis.max_acceleration};
}

// The jobs run once for the whole suite (each solve takes a fraction of a second).
class OptimizeJob : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    project_ = new Project(smallDlrProject());
    // One folder per process: ctest runs every test of the suite in a process
    // of its own, in parallel, and each runs this set-up.
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("stewart_optimize_job_" + std::to_string(::getpid())));
    std::filesystem::remove_all(*dir_);
    std::filesystem::create_directories(*dir_);
    axis_ = new JobOutcome(runJob(*project_, project_->jobs[0], *dir_));
    load_ = new JobOutcome(runJob(*project_, project_->jobs[1], *dir_));
    cut_short_ = new JobOutcome(runJob(*project_, project_->jobs[2], *dir_));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    std::filesystem::remove_all(*dir_, ec);
    delete cut_short_;
    delete load_;
    delete axis_;
    delete dir_;
    delete project_;
  }
  static const Project& project() { return *project_; }
  static const std::filesystem::path& dir() { return *dir_; }
  static const JobOutcome& axis() { return *axis_; }
  static const JobOutcome& load() { return *load_; }
  static const JobOutcome& cutShort() { return *cut_short_; }

 private:
  static inline Project* project_ = nullptr;
  static inline std::filesystem::path* dir_ = nullptr;
  static inline JobOutcome* axis_ = nullptr;
  static inline JobOutcome* load_ = nullptr;
  static inline JobOutcome* cut_short_ = nullptr;
};

TEST_F(OptimizeJob, Axis8AloneReachesTheStaticEstimateByHand) {
  const JobOutcome& o = axis();
  ASSERT_EQ(o.status, "ok") << o.message;
  EXPECT_EQ(o.kind, "optimize");
  const json& m = o.metrics;
  const Axis8ByHand hand = axis8ByHand(project().model);
  EXPECT_NEAR(hand.inertia, 345.8, 0.05);  // 30 + 250 + 500 * 0.1^2 + 80^2 * (0.008 + 0.0015)
  EXPECT_NEAR(hand.load, 490.5, 1e-9);     // 500 kg * 9.81 m/s^2 * 0.1 m
  EXPECT_NEAR(m["static_inertia_kg_m2"].get<double>(), hand.inertia, 1e-6 * hand.inertia);
  EXPECT_NEAR(m["static_load_N_m"].get<double>(), hand.load, 1e-3 * hand.load);
  EXPECT_NEAR(m["static_alpha_rad_per_s2"].get<double>(), 130.0 * kDeg, 1e-12);
  const double estimate = m["static_estimate_N_m"].get<double>();
  EXPECT_NEAR(estimate, hand.estimate(), 1e-3 * hand.estimate());
  // With the base at rest, M = I theta'' + m g r sin(theta) <= alpha I + M_L,
  // reached at full acceleration with the cabin's centre of mass level with the axis.
  const double positive = m["positive_peak_N_m"].get<double>(), negative = m["negative_peak_N_m"].get<double>();
  EXPECT_GE(positive, 0.99 * estimate);
  EXPECT_NEAR(positive, hand.estimate(), 0.01 * hand.estimate());
  EXPECT_NEAR(negative, -hand.estimate(), 0.01 * hand.estimate());
  EXPECT_NEAR(m["positive_ratio_to_static"].get<double>(), 1.0, 0.01);
  const double peak_time = m["positive_peak_time_s"].get<double>();
  EXPECT_GT(peak_time, 0.0);
  EXPECT_LT(peak_time, 5.0);
  EXPECT_EQ(m["positive_converged_starts"], 1);
  EXPECT_EQ(m["negative_converged_starts"], 1);
  // One start: best, worst and median are its peak.
  EXPECT_DOUBLE_EQ(m["positive_best_N_m"].get<double>(), positive);
  EXPECT_DOUBLE_EQ(m["positive_median_N_m"].get<double>(), positive);
  EXPECT_DOUBLE_EQ(m["negative_worst_N_m"].get<double>(), negative);
  EXPECT_THAT(m["positive_ipopt_status"].get<std::string>(), ::testing::AnyOf("SUCCESS", "STOP_AT_ACCEPTABLE_POINT"));
  EXPECT_EQ(m["starts"], 1);
  EXPECT_GT(m["iterations"].get<int>(), 0);
  EXPECT_GE(m["objective_evaluations"].get<int>(), m["iterations"].get<int>());
  EXPECT_GT(m["jacobian_evaluations"].get<int>(), 0);
  EXPECT_GT(m["solve_time_s"].get<double>(), 0.0);
  EXPECT_EQ(o.units["positive_peak_N_m"], "N m");
  EXPECT_EQ(o.units["static_inertia_kg_m2"], "kg m^2");
  EXPECT_EQ(o.units["positive_peak_time_s"], "s");
  EXPECT_THAT(o.message, HasSubstr("axis8: +"));
  EXPECT_THAT(o.message, HasSubstr("static estimate "));
  EXPECT_THAT(o.message, HasSubstr("1 start per sign converged"));
}

TEST_F(OptimizeJob, Axis8WritesTrajectoriesRunsAndHistory) {
  const JobOutcome& o = axis();
  ASSERT_EQ(o.status, "ok") << o.message;
  EXPECT_EQ(o.files,
            (std::vector<std::string>{"worst_axis8_positive_trajectory.csv", "worst_axis8_negative_trajectory.csv",
                                      "worst_axis8_runs.csv", "worst_axis8_history.csv"}));
  for (const char* sign : {"positive", "negative"}) {
    const std::vector<std::string> rows = lines(dir() / ("worst_axis8_" + std::string(sign) + "_trajectory.csv"));
    // One row per sample of the verification grid: the spans of 20 control
    // points, 4 constraint samples per span, 10 times as dense, both ends.
    const WorstCaseOptions defaults;
    const int spans = motorInputs(project().model, 20, 5.0).spline.spanCount();
    EXPECT_EQ(spans, 17);
    ASSERT_EQ(rows.size(), 1u + spans * defaults.constraint_samples_per_span * defaults.verification_density + 1u);
    const std::vector<std::string> header = cells(rows[0]);
    // t, 8 motors x 3, 2 axis torques, the value, the objective axis's motor speed and torque
    ASSERT_EQ(header.size(), 1u + 8u * 3u + 2u + 1u + 2u);
    EXPECT_EQ(rows[0].rfind("t_s,leg1_m,leg1_m_per_s,leg1_m_per_s2,leg2_m,", 0), 0u);
    EXPECT_THAT(rows[0], HasSubstr(",axis7_rad,axis7_rad_per_s,axis7_rad_per_s2,axis8_rad,axis8_rad_per_s,"
                                   "axis8_rad_per_s2,axis7_torque_N_m,axis8_torque_N_m,value_N_m,axis8_motor_rpm,"
                                   "axis8_motor_torque_N_m"));
    EXPECT_EQ(header.back(), "axis8_motor_torque_N_m");
    EXPECT_EQ(cells(rows[1])[0], "0");
    EXPECT_NEAR(std::stod(cells(rows.back())[0]), 5.0, 1e-9);
    double extreme = 0.0, largest_acceleration = 0.0;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const std::vector<std::string> c = cells(rows[r]);
      ASSERT_EQ(c.size(), header.size()) << "row " << r;
      const double value = std::stod(c[c.size() - 3]), axis8_torque = std::stod(c[c.size() - 4]);
      EXPECT_DOUBLE_EQ(value, axis8_torque);                              // the objective is axis 8's torque
      EXPECT_NEAR(std::stod(c[1]), std::stod(cells(rows[1])[1]), 1e-12);  // leg 1 held at its neutral length
      extreme = std::string(sign) == "positive" ? std::max(extreme, value) : std::min(extreme, value);
      largest_acceleration = std::max(largest_acceleration, std::abs(std::stod(c[1 + 7 * 3 + 2])));
    }
    EXPECT_NEAR(extreme, o.metrics[std::string(sign) + "_peak_N_m"].get<double>(), 1e-9 * std::abs(extreme));
    EXPECT_LE(largest_acceleration, 130.0 * kDeg * (1.0 + 1e-6));
  }
  const std::vector<std::string> runs = lines(dir() / "worst_axis8_runs.csv");
  ASSERT_EQ(runs.size(), 3u);  // header, one start per sign
  EXPECT_EQ(runs[0],
            "sign,start,peak_instant_s,ipopt_status,converged,feasible,best_iterate,iterations,objective_evaluations,"
            "gradient_evaluations,constraint_evaluations,jacobian_evaluations,wall_time_s,optimiser_value_N_m,"
            "peak_value_N_m,peak_time_s,max_relative_violation,worst_violation,refinements,peak_moves,"
            "constraint_samples");
  EXPECT_EQ(runs[1].rfind("positive,1,", 0), 0u);
  EXPECT_EQ(runs[2].rfind("negative,1,", 0), 0u);
  // t* is a knot (spacing 5 s / 17 spans): the first start's default is the
  // one nearest t_end / 2, and a peak search moves it from knot to knot.
  for (int r : {1, 2}) {
    const double spans = std::stod(cells(runs[r])[2]) / (5.0 / 17.0);
    EXPECT_NEAR(spans, std::round(spans), 1e-9) << runs[r];
  }
  EXPECT_EQ(cells(runs[1])[4], "true");  // converged
  EXPECT_EQ(cells(runs[1])[5], "true");  // feasible
  const std::vector<std::string> history = lines(dir() / "worst_axis8_history.csv");
  EXPECT_EQ(history[0], "sign,start,iteration,objective_N_m,primal_infeasibility,dual_infeasibility,barrier,step");
  EXPECT_GE(history.size(), 1u + 2u * 2u);
  EXPECT_EQ(history[1].rfind("positive,1,", 0), 0u);
  EXPECT_EQ(history.back().rfind("negative,1,", 0), 0u);
}

TEST_F(OptimizeJob, Axis8TablesAndFigures) {
  const JobOutcome& o = axis();
  ASSERT_TRUE(o.tables.is_object());
  ASSERT_EQ(o.tables["runs"].size(), 2u);
  const json& run = o.tables["runs"][0];
  EXPECT_EQ(run["sign"], "positive");
  EXPECT_EQ(run["start"], 1);
  EXPECT_EQ(run["converged"], true);
  EXPECT_DOUBLE_EQ(run["peak_value_N_m"].get<double>(), o.metrics["positive_peak_N_m"].get<double>());
  EXPECT_TRUE(o.tables["active_limits"]["positive"].is_array());
  EXPECT_TRUE(o.tables["active_limits"]["negative"].is_array());
  // Reaching alpha I + M_L needs axis 8 at its acceleration limit at the peak.
  bool acceleration_at_peak = false;
  for (const json& a : o.tables["active_limits"]["positive"])
    acceleration_at_peak = acceleration_at_peak || (a["motor"] == "axis8" && a["limit"] == "acceleration");
  EXPECT_TRUE(acceleration_at_peak) << o.tables["active_limits"].dump();
  std::vector<std::string> files;
  for (const Figure& f : o.figures) files.push_back(f.file);
  EXPECT_EQ(files, (std::vector<std::string>{
                       "worst_axis8_value.png", "worst_axis8_motion_positive_position.png",
                       "worst_axis8_motion_positive_velocity.png", "worst_axis8_motion_positive_acceleration.png",
                       "worst_axis8_motion_negative_position.png", "worst_axis8_motion_negative_velocity.png",
                       "worst_axis8_motion_negative_acceleration.png", "worst_axis8_history.png",
                       "worst_axis8_starts.png", "worst_axis8_motor.png"}));
  const Chart& value = o.figures[0].chart;
  ASSERT_EQ(value.series.size(), 2u);
  ASSERT_EQ(value.limits.size(), 2u);  // static estimate +-
  EXPECT_DOUBLE_EQ(value.limits[0].y, o.metrics["static_estimate_N_m"].get<double>());
  EXPECT_DOUBLE_EQ(value.limits[1].y, -o.metrics["static_estimate_N_m"].get<double>());
  EXPECT_EQ(value.y_unit, "N m");
  // Only axis 8 moves, and it reaches its acceleration limit: the fraction touches 1.
  const Chart& acceleration = o.figures[3].chart;
  ASSERT_EQ(acceleration.series.size(), 1u);
  EXPECT_EQ(acceleration.series[0].name, "axis8");
  double largest = 0.0;
  for (double y : acceleration.series[0].y) largest = std::max(largest, std::abs(y));
  EXPECT_NEAR(largest, 1.0, 1e-3);
  const Chart& starts = o.figures[o.figures.size() - 2].chart;
  ASSERT_EQ(starts.series.size(), 2u);
  EXPECT_EQ(starts.series[0].x, std::vector<double>{1.0});
  // The motor's operating points of both signs, each with its RMS mark; no motor named, so no curves.
  const Chart& motor = o.figures.back().chart;
  EXPECT_EQ(motor.series.size(), 4u);
  EXPECT_EQ(motor.x_unit, "rpm");
}

TEST_F(OptimizeJob, LoadCaseWritesTheFiniteElementLoadCase) {
  const JobOutcome& o = load();
  ASSERT_EQ(o.status, "ok") << o.message;
  EXPECT_EQ(o.files,
            (std::vector<std::string>{"bearing_positive_trajectory.csv", "bearing_runs.csv", "bearing_history.csv",
                                      "bearing_load_case.json", "bearing_positive_load_case.inp"}));
  EXPECT_FALSE(o.metrics.contains("static_estimate_N_m"));
  EXPECT_FALSE(o.metrics.contains("negative_peak_N_m"));
  // At rest the cabin hangs below the axis: no moment about it, so no ratio.
  EXPECT_NEAR(o.metrics["static_value_N_m"].get<double>(), 0.0, 1e-6);
  EXPECT_TRUE(o.metrics["positive_ratio_to_static"].is_null());
  // By hand: alpha times what turns beyond the cut (no reflected drive inertia) plus M_L.
  const Axis8ByHand hand = axis8ByHand(project().model);
  const double drive_side = hand.alpha * (hand.inertia - project().model.serial_axes[1].reflectedInertia()) + hand.load;
  EXPECT_NEAR(drive_side, 1137.1, 0.1);
  const double peak = o.metrics["positive_peak_N_m"].get<double>();
  EXPECT_NEAR(peak, drive_side, 0.01 * drive_side);
  EXPECT_THAT(o.message, HasSubstr("load:roll_drive: +"));
  EXPECT_THAT(o.message, HasSubstr("; at rest "));

  std::ifstream in(dir() / "bearing_load_case.json");
  const json doc = json::parse(in);
  EXPECT_EQ(doc["objective"], "load:roll_drive");
  const json& lc = doc["load_case"];
  EXPECT_EQ(lc["name"], "roll_drive");
  EXPECT_EQ(lc["cut"], "axis8");
  EXPECT_EQ(lc["frame"], "axis8");
  EXPECT_EQ(lc["component"], "mz");
  EXPECT_EQ(lc["unit"], "N m");
  EXPECT_EQ(lc["note"], "moment about the roll axis");
  EXPECT_EQ(lc["point_m"], json::parse("[0.0, 0.0, 0.0]"));
  EXPECT_EQ(doc["gravity_base_m_per_s2"], json::parse("[0.0, 0.0, -9.81]"));
  const json& positive = doc["signs"]["positive"];
  EXPECT_EQ(positive["ok"], true);
  EXPECT_DOUBLE_EQ(positive["peak_N_m"].get<double>(), peak);
  const json& wrench = positive["wrench"];
  ASSERT_EQ(wrench.size(), 6u);
  for (const char* key : {"fx_N", "fy_N", "fz_N", "mx_N_m", "my_N_m", "mz_N_m"})
    EXPECT_TRUE(wrench[key].is_number()) << key;
  EXPECT_NEAR(wrench["mz_N_m"].get<double>(), peak, 1e-9 * std::abs(peak));  // the maximised component
  // The axis carries the whole weight (650 kg) across its bearing: |f| >= m g at any instant.
  const double force =
      std::hypot(wrench["fx_N"].get<double>(), wrench["fy_N"].get<double>(), wrench["fz_N"].get<double>());
  EXPECT_GT(force, 0.99 * 650.0 * 9.81);
  for (const char* key : {"point_acceleration_m_per_s2", "angular_acceleration_rad_per_s2", "gravity_m_per_s2"}) {
    ASSERT_EQ(positive[key].size(), 3u) << key;
    for (const json& v : positive[key]) EXPECT_TRUE(v.is_number()) << key;
  }
  // At the peak the roll axis accelerates at its limit, about its own z axis.
  EXPECT_NEAR(positive["angular_acceleration_rad_per_s2"][2].get<double>(), hand.alpha, 1e-3 * hand.alpha);
  // Gravity in the turning load frame keeps the base frame's magnitude.
  double g = 0.0;
  for (const json& v : positive["gravity_m_per_s2"]) g += v.get<double>() * v.get<double>();
  EXPECT_NEAR(std::sqrt(g), 9.81, 1e-9);

  const std::vector<std::string> rows = lines(dir() / "bearing_positive_trajectory.csv");
  EXPECT_THAT(rows[0], HasSubstr(",value_N_m,fx_N,fy_N,fz_N,mx_N_m,my_N_m,mz_N_m,ax_m_per_s2,ay_m_per_s2,"
                                 "az_m_per_s2,alphax_rad_per_s2,alphay_rad_per_s2,alphaz_rad_per_s2,gx_m_per_s2,"
                                 "gy_m_per_s2,gz_m_per_s2"));
  const std::size_t columns = cells(rows[0]).size();
  EXPECT_EQ(columns, 1u + 8u * 3u + 2u + 1u + 6u + 9u);
  for (std::size_t r = 1; r < rows.size(); ++r) ASSERT_EQ(cells(rows[r]).size(), columns) << "row " << r;
}

// The report's load-case table: one row per sign with the wrench at the
// peak and a link to the FE include.
TEST_F(OptimizeJob, TheReportListsTheLoadCaseWithItsInclude) {
  const JobOutcome& o = load();
  ASSERT_TRUE(o.tables.contains("load_case"));
  EXPECT_EQ(o.tables["load_case"]["signs"]["positive"]["fe_include"], "bearing_positive_load_case.inp");
  ProjectRun run;
  run.jobs = {o};
  const std::string md = runReportMarkdown(run);
  EXPECT_THAT(md, HasSubstr("## Load cases\n"));
  EXPECT_THAT(md, HasSubstr("| roll_drive | axis8, axis8, [0.0,0.0,0.0] | positive | "));
  EXPECT_THAT(md, HasSubstr("[bearing_positive_load_case.inp](bearing_positive_load_case.inp) |\n"));
  EXPECT_LT(md.find("## Load cases"), md.find("## " + o.name)) << "the table before the jobs' details";
}

// The load case's CalculiX include, loaded into CalculiX itself (Debian's
// calculix-ccx): a steel cube fixed at its base carries it through a rigid top
// face whose reference node is the load point (the origin). The reactions must
// balance it: the base takes the carried body's wrench, the forces summed and
// the moments of the base nodes' reactions about the load point, to the 7
// digits CalculiX prints.
TEST_F(OptimizeJob, TheLoadCaseIncludeLoadsIntoCalculixInEquilibriumWithTheWrench) {
  ASSERT_EQ(load().status, "ok") << load().message;
  const std::filesystem::path fe = dir() / "calculix";
  std::filesystem::create_directories(fe);
  const std::vector<Vec3> base{{-0.5, -0.5, -1.0}, {0.5, -0.5, -1.0}, {0.5, 0.5, -1.0}, {-0.5, 0.5, -1.0}};
  std::ofstream model(fe / "model.inp");
  model << "*NODE\n";
  for (int i = 0; i < 4; ++i) model << i + 1 << ", " << base[i].x() << ", " << base[i].y() << ", -1.0\n";
  for (int i = 0; i < 4; ++i) model << i + 5 << ", " << base[i].x() << ", " << base[i].y() << ", 0.0\n";
  model << "9, 0.0, 0.0, 0.0\n10, 0.0, 0.0, 0.0\n"
        << "*ELEMENT, TYPE=C3D8, ELSET=EALL\n1, 1, 2, 3, 4, 5, 6, 7, 8\n"
        << "*NSET, NSET=FIXED\n1, 2, 3, 4\n*NSET, NSET=TOP\n5, 6, 7, 8\n"
        << "*NSET, NSET=LOAD_POINT\n9\n*NSET, NSET=LOAD_ROTATION\n10\n"
        << "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1E11, 0.3\n*SOLID SECTION, ELSET=EALL, MATERIAL=STEEL\n"
        << "*RIGID BODY, NSET=TOP, REF NODE=9, ROT NODE=10\n*BOUNDARY\nFIXED, 1, 3\n*STEP\n*STATIC\n"
        << "*INCLUDE, INPUT=" << (dir() / "bearing_positive_load_case.inp").string() << "\n"
        << "*NODE PRINT, NSET=FIXED\nRF\n*END STEP\n";
  model.close();
  const std::string command = "cd '" + fe.string() + "' && OMP_NUM_THREADS=1 ccx -i model > ccx.log 2>&1";
  if (std::system(command.c_str()) != 0) {
    std::ifstream log(fe / "ccx.log");
    FAIL() << "ccx (Debian calculix-ccx, scripts/install-deps.sh) failed:\n" << log.rdbuf();
  }
  Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
  int nodes = 0;
  std::ifstream dat(fe / "model.dat");
  for (std::string line; std::getline(dat, line);) {
    std::istringstream row(line);
    int node = 0;
    Vec3 f;
    if (!(row >> node >> f.x() >> f.y() >> f.z()) || node < 1 || node > 4) continue;
    force += f;
    moment += base[node - 1].cross(f);
    ++nodes;
  }
  ASSERT_EQ(nodes, 4) << "no reactions in " << (fe / "model.dat");
  std::ifstream in(dir() / "bearing_load_case.json");
  const json doc = json::parse(in);
  const json& wrench = doc["signs"]["positive"]["wrench"];
  const Vec3 f(wrench["fx_N"].get<double>(), wrench["fy_N"].get<double>(), wrench["fz_N"].get<double>());
  const Vec3 m(wrench["mx_N_m"].get<double>(), wrench["my_N_m"].get<double>(), wrench["mz_N_m"].get<double>());
  const double scale = std::max(f.norm(), m.norm());
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(force[c], f[c], 1e-6 * scale) << c;
    EXPECT_NEAR(moment[c], m[c], 1e-6 * scale) << c;
  }
}

TEST_F(OptimizeJob, UnconvergedSolveFailsTheJobButKeepsItsFiles) {
  const JobOutcome& o = cutShort();
  EXPECT_EQ(o.status, "failed");
  EXPECT_THAT(o.message, HasSubstr("failed (positive: "));
  EXPECT_THAT(o.message, HasSubstr("Ipopt MAXITER_EXCEEDED"));
  EXPECT_THAT(o.message, HasSubstr("): axis8: "));  // then the engine's own account
  EXPECT_EQ(o.metrics["positive_ipopt_status"], "MAXITER_EXCEEDED");
  EXPECT_EQ(o.metrics["positive_converged_starts"], 0);
  EXPECT_TRUE(o.metrics["positive_median_N_m"].is_null());
  // Two iterations per solve; the run may re-solve after refinements or a moved t*.
  const WorstCaseOptions defaults;
  EXPECT_GE(o.metrics["iterations"].get<int>(), 2);
  EXPECT_LE(o.metrics["iterations"].get<int>(), 2 * (1 + defaults.refinement_rounds + defaults.peak_search_rounds));
  EXPECT_EQ(lines(dir() / "cut_short_runs.csv").size(), 2u);
  EXPECT_EQ(cells(lines(dir() / "cut_short_runs.csv")[1])[4], "false");  // converged
}

// A result put together by hand: the summary and metrics without a solve.
WorstCaseResult handMadeResult(double at_rest) {
  WorstCaseResult r;
  r.objective = "load:tilt";
  r.unit = "N m";
  r.static_estimate.value = at_rest;
  r.options.starts = 1;
  r.options.signs = {1};
  WorstCaseRun run;
  run.solve.status = "SUCCESS";
  run.solve.converged = true;
  run.feasible = true;
  run.peak_value = 6650.0;
  run.peak_time_s = 1.5;
  r.runs.push_back(run);
  WorstCaseSign sign;
  sign.best_run = 0;
  sign.converged_runs = 1;
  sign.best = sign.worst = sign.median = 6650.0;
  r.signs.push_back(sign);
  r.ok = true;
  return r;
}

// The sign whose best peak is the larger in magnitude: "positive" or "negative".
std::string largerSign(const json& metrics) {
  return std::abs(metrics["positive_peak_N_m"].get<double>()) >= std::abs(metrics["negative_peak_N_m"].get<double>())
             ? "positive"
             : "negative";
}

// Motor-side sizing of axis 8 alone (the hand-derivable case above) with a
// catalogue-style motor behind a lossy gear: the job's motor figures equal the
// gear formula applied by hand to its own trajectory file, and the verdict
// follows the motor's intermittent torque.
TEST(OptimizeJobMotor, TheMotorDutyFollowsTheGearFromTheTrajectoryFile) {
  json doc = readJsonFile(test::sourceDir() / "projects" / "dlr_8dof.json");
  json& axis8 = doc["platform"]["serial_axes"][1];
  axis8["gear_efficiency"] = 0.9;
  axis8["gear_efficiency_back_driven"] = 0.8;
  axis8["motor"] = {{"name", "test motor"}, {"rated_torque", 5.0}, {"peak_torque", 15.0}, {"max_speed_rpm", 3000.0}};
  doc["jobs"] = json::parse(R"([{"name": "m8", "kind": "optimize", "objective": "axis8", "move": ["axis8"],
    "control_points": 20, "t_end": 5.0, "starts": 1, "signs": "positive"}])");
  const auto run = [&](const std::filesystem::path& dir) {
    const Project p =
        parseProject(doc, (test::sourceDir() / "projects" / "dlr_8dof.json").string(), test::sourceDir() / "projects");
    return runJob(p, p.jobs[0], dir);
  };
  test::TempDir dir;
  const JobOutcome o = run(dir.path());
  ASSERT_EQ(o.status, "ok") << o.message;
  ASSERT_FALSE(o.figures.empty());
  EXPECT_EQ(o.figures.back().file, "m8_motor.png");
  EXPECT_EQ(o.figures.back().chart.series.size(), 4u);  // positive trace, its RMS mark, S3 and S1 curves
  // By hand from the trajectory: tau_m = J N a + tau_load / (N eta_d) or tau_load eta_b / N.
  const std::vector<std::string> rows = lines(dir.path() / "m8_positive_trajectory.csv");
  const std::vector<std::string> header = cells(rows[0]);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t w_col = column("axis8_rad_per_s"), a_col = column("axis8_rad_per_s2"),
                    tau_col = column("axis8_torque_N_m"), motor_col = column("axis8_motor_torque_N_m"),
                    rpm_col = column("axis8_motor_rpm");
  ASSERT_LT(tau_col, header.size());
  ASSERT_LT(motor_col, header.size());
  ASSERT_LT(rpm_col, header.size());
  const double n = 80.0, j = 0.008 + 0.0015;
  double peak = 0.0, peak_speed = 0.0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string> c = cells(rows[r]);
    const double w = std::stod(c[w_col]), a = std::stod(c[a_col]), tau = std::stod(c[tau_col]);
    const double load = tau - n * n * j * a;
    const double motor = j * n * a + (load * w < 0.0 ? load * 0.8 / n : load / (n * 0.9));
    // The file's own motor columns: the same formula, sample by sample.
    EXPECT_NEAR(std::stod(c[motor_col]), motor, 1e-9 * (1.0 + std::abs(motor))) << "row " << r;
    EXPECT_NEAR(std::stod(c[rpm_col]), n * w * 60.0 / (2.0 * std::numbers::pi), 1e-9 * (1.0 + std::abs(n * w)));
    peak = std::max(peak, std::abs(motor));
    peak_speed = std::max(peak_speed, std::abs(n * w));
  }
  const json& m = o.metrics;
  EXPECT_NEAR(m["positive_motor_peak_torque_N_m"].get<double>(), peak, 1e-6 * peak);
  EXPECT_NEAR(m["positive_motor_peak_speed_rpm"].get<double>(), peak_speed * 60.0 / (2.0 * std::numbers::pi), 1e-6);
  EXPECT_GT(peak, 0.5 * 15.0);  // the test motor is sized near the duty, so the verdict is not trivial
  const bool fits = peak <= 15.0;
  EXPECT_EQ(m["motor_pass"].get<bool>(), fits && m["positive_motor_continuous_margin"].get<double>() >= 0.0 &&
                                             m["positive_motor_speed_margin"].get<double>() >= 0.0);
  EXPECT_EQ(m["motor"], "test motor");
  ASSERT_EQ(o.tables["motor_duty"].size(), 1u);
  EXPECT_THAT(o.tables["motor_duty"][0]["verdict"].get<std::string>(),
              HasSubstr(m["motor_pass"].get<bool>() ? "pass" : "fail"));
  EXPECT_THAT(o.message, HasSubstr("; motor test motor: "));
  // A motor with twice the duty's peak passes the intermittent check with margin 1/2.
  axis8["motor"]["peak_torque"] = 2.0 * peak;
  axis8["motor"]["rated_torque"] = 2.0 * peak;
  axis8["motor"]["max_speed_rpm"] = 6000.0;
  test::TempDir again;
  const JobOutcome big = run(again.path());
  ASSERT_EQ(big.status, "ok") << big.message;
  EXPECT_EQ(big.metrics["motor_pass"], true) << big.message;
  EXPECT_NEAR(big.metrics["positive_motor_intermittent_margin"].get<double>(), 0.5, 1e-6);
}

// The README's figures for the example's worst cases (`stewart run
// projects/dlr_8dof.json --jobs worst_case_axis7,worst_case_axis8`, section
// "Worst-case motor torque"), each to the precision it is printed with:
// axis 7 6.73 kN m, 5.93 times alpha I = 1134 N m, at 1.85 s, its three starts
// within 1.7 %; axis 8 4.19 kN m, 3.28 times alpha I + M_L = 1275 N m, the
// three screened starts from 4.17 kN m.
TEST(OptimizeJobExample, Issue14Case12_WorstCasesOfTheExampleMatchTheReadmeFigures) {
  const Project p = loadProject(test::sourceDir() / "projects" / "dlr_8dof.json");
  test::TempDir dir;
  const JobOutcome axis7 = runJob(p, jobNamed(p, "worst_case_axis7"), dir.path());
  ASSERT_EQ(axis7.status, "ok") << axis7.message;
  const json& m7 = axis7.metrics;
  const std::string s7 = largerSign(m7);
  EXPECT_NEAR(std::abs(m7[s7 + "_peak_N_m"].get<double>()), 6.73e3, 0.005e3) << m7.dump();
  EXPECT_NEAR(m7[s7 + "_ratio_to_static"].get<double>(), 5.93, 0.005);
  EXPECT_NEAR(m7["static_estimate_N_m"].get<double>(), 1134.0, 0.5);
  EXPECT_NEAR(m7[s7 + "_peak_time_s"].get<double>(), 1.85, 0.005);
  // Where the README says the peak is: 0.20 m above home, 0.29 m to the side,
  // rolled -11.5 deg, yawed 9.6 deg, condition 2.08.
  EXPECT_NEAR(m7[s7 + "_peak_z_offset_m"].get<double>(), 0.20, 0.005);
  EXPECT_NEAR(m7[s7 + "_peak_x_offset_m"].get<double>(), -0.29, 0.005);
  EXPECT_NEAR(m7[s7 + "_peak_roll_offset_rad"].get<double>() * 180.0 / std::numbers::pi, -11.5, 0.1);
  EXPECT_NEAR(m7[s7 + "_peak_yaw_offset_rad"].get<double>() * 180.0 / std::numbers::pi, 9.6, 0.1);
  EXPECT_NEAR(m7[s7 + "_peak_condition_number"].get<double>(), 2.08, 0.005);
  for (const char* sign : {"positive", "negative"}) {
    SCOPED_TRACE(sign);
    const double best = std::abs(m7[std::string(sign) + "_best_N_m"].get<double>());
    const double worst = std::abs(m7[std::string(sign) + "_worst_N_m"].get<double>());
    EXPECT_LE((best - worst) / best, 0.017);
  }

  const JobOutcome axis8 = runJob(p, jobNamed(p, "worst_case_axis8"), dir.path());
  ASSERT_EQ(axis8.status, "ok") << axis8.message;
  const json& m8 = axis8.metrics;
  const std::string s8 = largerSign(m8);
  EXPECT_NEAR(std::abs(m8[s8 + "_peak_N_m"].get<double>()), 4.09e3, 0.005e3) << m8.dump();
  EXPECT_NEAR(m8[s8 + "_ratio_to_static"].get<double>(), 3.21, 0.005);
  EXPECT_NEAR(m8["static_estimate_N_m"].get<double>(), 1275.0, 0.5);
  const double lowest =
      std::min(std::abs(m8["positive_worst_N_m"].get<double>()), std::abs(m8["negative_worst_N_m"].get<double>()));
  EXPECT_NEAR(lowest, 3.89e3, 0.005e3);  // the three screened starts solved to the end
  // Issue 16 part 6: each sign's worst case, followed in the simulation with
  // all eight motors on the example's 20 kN actuators (the legs' forces
  // bounded in the optimiser), delivers the inverse dynamics' peak within
  // 2 % (README: 0.04 % for axis 7, 0.2 and 0.4 % for axis 8).
  for (const json* m : {&m7, &m8})
    for (const char* sign : {"positive", "negative"}) {
      SCOPED_TRACE(sign);
      const std::string k = std::string(sign) + "_simulated_";
      EXPECT_EQ((*m)[k + "status"], "completed");
      EXPECT_LT(std::abs((*m)[k + "peak_difference"].get<double>()), 0.02);
      EXPECT_LT((*m)[k + "rms_difference"].get<double>(), 0.01);
    }
  EXPECT_LT(std::abs(m7["negative_simulated_peak_difference"].get<double>()), 1e-3);
  EXPECT_EQ(m7["negative_simulated_saturated_samples"].get<double>(), 0);
  EXPECT_NEAR(std::abs(m8["negative_simulated_peak_difference"].get<double>()), 0.0024, 0.0005);
  EXPECT_NEAR(std::abs(m8["positive_simulated_peak_difference"].get<double>()), 0.0040, 0.0005);
  EXPECT_LT(m8["negative_simulated_saturated_samples"].get<double>(), 30);  // of 3001
  // Axis 7's motion needs 13.9 kN of the legs' 20 kN; axis 8's puts two legs
  // at their 20 kN at the peak and a third at its force-speed limit.
  EXPECT_NEAR(m7["negative_peak_leg_force_N"].get<double>(), 13.9e3, 0.05e3);
  EXPECT_NEAR(std::abs(m8["negative_peak_leg_force_N"].get<double>()), 20.0e3, 1.0);
  EXPECT_THAT(axis8.message, HasSubstr("; simulated with all motors: "));
  EXPECT_THAT(axis8.message, Not(HasSubstr("above its")));
  // The legs' motor side on the EMC-100 cylinders (README): axis 7's worst case
  // asks 62.0 N m of a leg motor (leg 3), axis 8's 78.7 N m (leg 2), of their
  // 100.8 N m; up to 1738 and 1586 rpm of 2190.
  EXPECT_NEAR(m7["negative_leg_motor_peak_torque_N_m"].get<double>(), 62.0, 0.05);
  EXPECT_EQ(m7["negative_leg_motor_peak_torque_leg"], 3);
  EXPECT_NEAR(m7["negative_leg_motor_peak_speed_rpm"].get<double>(), 1738.0, 1.0);
  EXPECT_NEAR(m8["positive_leg_motor_peak_torque_N_m"].get<double>(), 78.7, 0.05);
  EXPECT_NEAR(m8["positive_leg_motor_peak_speed_rpm"].get<double>(), 1586.0, 1.0);
  EXPECT_THAT(axis8.message, HasSubstr("; leg drives: positive 78.66 N m (leg 2) of their 100.8 N m"));
  // Axis 8's peak near the edge of the envelope: 0.44 m to the side (the y
  // limit is 0.45 m), 0.37 m back, 0.20 m below home.
  EXPECT_NEAR(std::abs(m8[s8 + "_peak_y_offset_m"].get<double>()), 0.44, 0.005);
  EXPECT_NEAR(m8[s8 + "_peak_x_offset_m"].get<double>(), -0.37, 0.005);
  EXPECT_NEAR(m8[s8 + "_peak_z_offset_m"].get<double>(), -0.20, 0.005);
}

// Global-optimum evidence (issue 16 part 7): with the example's screening, two
// further seeds find the same axis-8 worst case, both signs, within 0.1 %
// (the example's own seed 1 is the test above). Without screening, the 3
// starts of seed 1 reach 4.09 and -3.90 kN m; with 16 screened starts seed 3
// reached only 3.90 for the positive sign.
TEST(OptimizeJobExample, Issue16Case7_Axis8WorstCaseIsFoundWithEverySeed) {
  const Project p = loadProject(test::sourceDir() / "projects" / "dlr_8dof.json");
  for (int seed : {2, 3}) {
    SCOPED_TRACE(seed);
    JobSpec job = jobNamed(p, "worst_case_axis8");
    std::get<OptimizeJobSpec>(job.spec).options.seed = static_cast<std::uint64_t>(seed);
    test::TempDir dir;
    const JobOutcome outcome = runJob(p, job, dir.path());
    ASSERT_EQ(outcome.status, "ok") << outcome.message;
    EXPECT_NEAR(outcome.metrics["positive_peak_N_m"].get<double>(), 4089.0, 4.0) << outcome.message;
    EXPECT_NEAR(outcome.metrics["negative_peak_N_m"].get<double>(), -4089.0, 4.0) << outcome.message;
  }
}

// Issue 16 part 3, the brake-holding worst case (README): each axis held at 0
// while the hexapod moves within every limit; the brake must hold 4.60 kN m
// on axis 7 and 2.26 kN m on axis 8, at the motor shaft that divided by the
// gear ratio (the motor does not turn).
TEST(OptimizeJobExample, Issue16Case3_BrakeHoldingWorstCasesMatchTheReadme) {
  const Project p = loadProject(test::sourceDir() / "projects" / "dlr_8dof.json");
  test::TempDir dir;
  const std::pair<const char*, double> cases[] = {{"brake_axis7", 4604.0}, {"brake_axis8", 2265.0}};
  for (const auto& [name, expected] : cases) {
    SCOPED_TRACE(name);
    const JobOutcome o = runJob(p, jobNamed(p, name), dir.path());
    ASSERT_EQ(o.status, "ok") << o.message;
    const int axis = std::string(name) == "brake_axis7" ? 0 : 1;
    const double ratio = p.model.serial_axes[axis].gear_ratio;
    for (const char* sign : {"positive", "negative"}) {
      const std::string k = sign;
      const double peak = std::abs(o.metrics[k + "_peak_N_m"].get<double>());
      EXPECT_NEAR(peak, expected, 5.0) << o.message;
      EXPECT_EQ(o.metrics[k + "_motor_peak_speed_rpm"].get<double>(), 0.0);  // held
      EXPECT_NEAR(o.metrics[k + "_motor_peak_torque_N_m"].get<double>(), peak / ratio, 1e-6 * peak);
    }
  }
}

TEST(OptimizeJobReport, RoundOffAtRestGivesNoRatio) {
  // A moment that vanishes at rest by symmetry comes out as round-off.
  const WorstCaseResult r = handMadeResult(-3e-14);
  json metrics, units;
  worstCaseMetrics(loadProject(test::sourceDir() / "projects" / "dlr_8dof.json").model, r, metrics, units);
  EXPECT_TRUE(metrics["positive_ratio_to_static"].is_null());
  EXPECT_EQ(worstCaseSummary(r), "load:tilt: +6650 N m at 1.5 s; at rest 0 N m; 1 start per sign converged");
  const WorstCaseResult real = handMadeResult(-1330.0);
  json real_metrics;
  worstCaseMetrics(loadProject(test::sourceDir() / "projects" / "dlr_8dof.json").model, real, real_metrics, units);
  EXPECT_DOUBLE_EQ(real_metrics["positive_ratio_to_static"].get<double>(), 5.0);
  EXPECT_EQ(worstCaseSummary(real),
            "load:tilt: +6650 N m at 1.5 s; at rest -1330 N m (x5); 1 start per sign converged");
}

TEST(OptimizeJobReport, UnitSuffixesAndSignWords) {
  EXPECT_EQ(unitKeySuffix("N m"), "N_m");
  EXPECT_EQ(unitKeySuffix("N"), "N");
  EXPECT_STREQ(signWord(1), "positive");
  EXPECT_STREQ(signWord(-1), "negative");
}

}  // namespace
}  // namespace stewart

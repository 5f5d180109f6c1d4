// `gust simulate` as a real process (the executable CMake built, GUST_EXE): exit codes, located
// errors, the --dump and --energy formats, and that a failed run writes nothing.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Result {
    int exit_code = -1;
    std::string err;  // stderr
    std::string out;  // stdout
};

std::string slurp(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    return lines;
}

std::vector<std::string> split(const std::string& line, char sep = ',') {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, sep))
        fields.push_back(field);
    return fields;
}

/// A scratch directory, removed with its contents at the end of the test.
class TempDir {
public:
    TempDir() {
        std::string pattern = (fs::temp_directory_path() / "gust_simulate_XXXXXX").string();
        REQUIRE(::mkdtemp(pattern.data()) != nullptr);
        path_ = pattern;
    }
    ~TempDir() {
        std::error_code ignored;
        fs::remove_all(path_, ignored);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    fs::path operator/(const std::string& name) const { return path_ / name; }
    const fs::path& path() const { return path_; }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(path_ / name, std::ios::binary) << text;
        return (path_ / name).string();
    }
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(path_))
            names.push_back(e.path().filename());
        std::sort(names.begin(), names.end());
        return names;
    }

private:
    fs::path path_;
};

/// Runs GUST_EXE with `args` (no shell), stdout and stderr captured through files in `dir`.
Result run_gust(const TempDir& dir, const std::vector<std::string>& args) {
    const fs::path out_file = dir / ".stdout";
    const fs::path err_file = dir / ".stderr";
    std::vector<std::string> storage{GUST_EXE};
    storage.insert(storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : storage)
        argv.push_back(s.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        if (!std::freopen(out_file.c_str(), "wb", stdout) ||
            !std::freopen(err_file.c_str(), "wb", stderr)) {
            std::_Exit(126);
        }
        ::execv(GUST_EXE, argv.data());
        std::_Exit(127);
    }
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    Result r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(out_file);
    r.err = slurp(err_file);
    fs::remove(out_file);
    fs::remove(err_file);
    return r;
}

std::string first_line(const std::string& text) {
    return text.substr(0, text.find('\n'));
}

/// Three explicit particles (one pinned) and no forces: each moves with its constant velocity.
constexpr const char* kDriftScene = R"([simulation]
dt = 0.01
[[particles]]
position = [0.1, 0.0, 0.0]
[[particles]]
position = [0.0, 1.0, 0.0]
velocity = [1.0, 2.0, -0.5]
[[particles]]
position = [0.0, 0.0, 3.0]
pinned = true
)";

}  // namespace

TEST_CASE("every malformed scene exits 2 with its located error and writes no file",
          "[game][simulate]") {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(GUST_SCENE_TEST_DIR "/bad")) {
        if (e.path().extension() == ".toml")
            files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    REQUIRE(files.size() >= 20);
    for (const fs::path& file : files) {
        DYNAMIC_SECTION(file.filename().string()) {
            TempDir dir;
            // "# expect: LINE:COL: MESSAGE" on the first line (see tests/scene/bad_scene_test.cpp)
            const std::string expect =
                first_line(slurp(file)).substr(std::string("# expect: ").size());
            const std::string where = expect.substr(0, expect.find(": "));
            const std::string message = expect.substr(where.size() + 2);
            const Result r = run_gust(
                dir, {"simulate", file.string(), "--steps", "10", "--dump",
                      (dir / "state.csv").string(), "--energy", (dir / "energy.csv").string()});
            INFO(r.err);
            CHECK(r.exit_code == 2);
            const std::string line = first_line(r.err);
            CHECK_THAT(line, Catch::StartsWith(file.string() + ":" + where + ": error: "));
            CHECK_THAT(line, Catch::Contains(message));
            CHECK(dir.entries().empty());
        }
    }
}

TEST_CASE("the dump lists every live particle in id order with round-trip precision",
          "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("drift.toml", kDriftScene);
    const std::string dump = (dir / "state.csv").string();
    const Result r = run_gust(dir, {"simulate", scene, "--steps", "100", "--dump", dump});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(dir.entries() == std::vector<std::string>{"drift.toml", "state.csv"});
    const auto rows = lines_of(slurp(dump));
    REQUIRE(rows.size() == 4);
    CHECK(rows[0] == "id,x,y,z,vx,vy,vz");
    // Particle 0 rests at x = 0.1: %.17g shows the double nearest 0.1 in full.
    CHECK(rows[1] == "0,0.10000000000000001,0,0,0,0,0");
    CHECK(rows[3] == "2,0,0,3,0,0,0");
    const auto moving = split(rows[2]);
    REQUIRE(moving.size() == 7);
    CHECK(moving[0] == "1");
    CHECK(std::stod(moving[1]) == Approx(1.0).margin(1e-12));
    CHECK(std::stod(moving[2]) == Approx(3.0).margin(1e-12));
    CHECK(std::stod(moving[3]) == Approx(-0.5).margin(1e-12));
    CHECK(moving[4] == "1");
    CHECK(moving[5] == "2");
    CHECK(moving[6] == "-0.5");
}

TEST_CASE("a float run dumps its state with 9 significant digits", "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("drift.toml", kDriftScene);
    const std::string dump = (dir / "state.csv").string();
    const Result r =
        run_gust(dir, {"simulate", scene, "--steps", "3", "--precision", "float", "--dump", dump});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.err, Catch::Contains("float"));
    const auto rows = lines_of(slurp(dump));
    REQUIRE(rows.size() == 4);
    CHECK(rows[1] == "0,0.100000001,0,0,0,0,0");  // 0.1f printed with %.9g
}

TEST_CASE("emitted particles take the ids after the explicit ones and are dumped in id order",
          "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("burst.toml", R"([simulation]
dt = 0.01
seed = 5
[[particles]]
position = [0, 5, 0]
[[particles]]
position = [1, 5, 0]
[[emitters]]
shape = "sphere"
radius = 0.5
bursts = [{ time = 0.0, count = 40 }]
speed = [0.5, 1.5]
lifetime = [0.05, 1.0]
)");
    const std::string dump = (dir / "state.csv").string();
    const Result r = run_gust(dir, {"simulate", scene, "--duration", "0.5", "--dump", dump});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const auto rows = lines_of(slurp(dump));
    REQUIRE(rows.size() >= 3);
    REQUIRE(rows.size() < 2 + 1 + 40);  // some emitted particles have died by t = 0.5 s
    std::vector<unsigned long> ids;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        const auto fields = split(rows[i]);
        REQUIRE(fields.size() == 7);
        ids.push_back(std::stoul(fields[0]));
    }
    CHECK(ids[0] == 0);
    CHECK(ids[1] == 1);
    CHECK(std::is_sorted(ids.begin(), ids.end()));
    CHECK(std::adjacent_find(ids.begin(), ids.end()) == ids.end());
    CHECK(ids.back() < 42);
    for (std::size_t i = 2; i < ids.size(); ++i)
        CHECK(ids[i] >= 2);
}

TEST_CASE("the energy file has step 0 and every step after, with t = step dt", "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("fall.toml", R"([simulation]
dt = 0.01
[[particles]]
position = [0.0, 10.0, 0.0]
velocity = [3.0, 0.0, 0.0]
mass = 2.0
[[forces]]
type = "gravity"
)");
    const std::string energy = (dir / "energy.csv").string();
    const Result r = run_gust(dir, {"simulate", scene, "--steps", "50", "--energy", energy});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const auto rows = lines_of(slurp(energy));
    REQUIRE(rows.size() == 1 + 51);
    CHECK(rows[0] == "step,t,kinetic,potential,total");
    for (std::size_t i = 1; i < rows.size(); ++i) {
        const auto f = split(rows[i]);
        REQUIRE(f.size() == 5);
        CHECK(std::stoul(f[0]) == i - 1);
        CHECK(std::stod(f[1]) == Approx(0.01 * double(i - 1)).margin(1e-15));
        CHECK(std::stod(f[4]) == Approx(std::stod(f[2]) + std::stod(f[3])).margin(1e-12));
    }
    const auto initial = split(rows[1]);
    CHECK(std::stod(initial[2]) == 9.0);                      // m v^2 / 2 = 2 * 9 / 2
    CHECK(std::stod(initial[3]) == Approx(2 * 9.81 * 10.0));  // -m a . x
    // Free fall conserves the total (the constant-acceleration update is exact).
    const auto last = split(rows.back());
    CHECK(std::stod(last[4]) == Approx(std::stod(initial[4])).epsilon(1e-12));
}

TEST_CASE("the step count follows dt and duration, by default the scene's duration",
          "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("short.toml", R"([simulation]
dt = 0.02
duration = 0.5
[[particles]]
position = [0, 0, 0]
)");
    const std::string energy = (dir / "energy.csv").string();
    Result r = run_gust(dir, {"simulate", scene, "--energy", energy});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(lines_of(slurp(energy)).size() == 1 + 26);  // 0.5 s / 0.02 s = 25 steps, plus step 0
    CHECK_THAT(r.err, Catch::Contains("25 steps"));
    r = run_gust(dir, {"simulate", scene, "--dt", "0.01", "--duration", "1", "--energy", energy});
    REQUIRE(r.exit_code == 0);
    const auto rows = lines_of(slurp(energy));
    REQUIRE(rows.size() == 1 + 101);
    CHECK(split(rows.back())[0] == "100");
    CHECK(std::stod(split(rows.back())[1]) == Approx(1.0));
}

TEST_CASE("a one-line summary of steps, particles and wall time goes to stderr",
          "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("drift.toml", kDriftScene);
    const Result r = run_gust(dir, {"simulate", scene, "--steps", "7", "--integrator", "rk4"});
    REQUIRE(r.exit_code == 0);
    const auto lines = lines_of(r.err);
    REQUIRE(lines.size() == 1);
    CHECK_THAT(lines[0], Catch::StartsWith("gust simulate: 7 steps"));
    CHECK_THAT(lines[0], Catch::Contains("rk4"));
    CHECK_THAT(lines[0], Catch::Contains("3 particles"));
    CHECK_THAT(lines[0], Catch::Contains("s wall"));
    CHECK(r.out.empty());
}

TEST_CASE("the verbose flag prints the step plan", "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("drift.toml", kDriftScene);
    const Result r = run_gust(dir, {"simulate", scene, "--steps", "1", "--verbose"});
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.err, Catch::StartsWith("integrator: "));
}

/// Sets an environment variable for the scope (the child processes run_gust starts inherit it).
class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
    ~ScopedEnv() { ::unsetenv(name_); }
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;

private:
    const char* name_;
};

TEST_CASE("GUST_ISA picks the kernels' instruction set, which the verbose plan names",
          "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("drift.toml", kDriftScene);
    const ScopedEnv isa("GUST_ISA", "sse2");
    const Result r = run_gust(dir, {"simulate", scene, "--steps", "1", "--verbose"});
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.err, Catch::Contains("\ninstruction set:       sse2\n"));
}

TEST_CASE("a GUST_ISA that cannot be honoured exits 2 before any work", "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("drift.toml", kDriftScene);
    const std::string dump = (dir / "dump.csv").string();
    const ScopedEnv isa("GUST_ISA", "avx3");
    const Result r = run_gust(dir, {"simulate", scene, "--steps", "1", "--dump", dump});
    CHECK(r.exit_code == 2);
    CHECK(r.err ==
          "gust: error: GUST_ISA=avx3: not an instruction set (use sse2, avx2 or avx512)\n");
    CHECK(r.out.empty());
    CHECK_FALSE(fs::exists(dump));
}

TEST_CASE("a blow-up exits 3 naming the step, particle and quantity, and writes nothing",
          "[game][simulate]") {
    TempDir dir;
    // Explicit Euler on an undamped spring at w dt = 100 grows |x| by ~100 a step.
    const std::string scene = dir.write("unstable.toml", R"([simulation]
dt = 0.1
integrator = "euler"
[[particles]]
position = [0, 0, 0]
pinned = true
[[particles]]
position = [1, 0, 0]
velocity = [0, 1, 0]
[[springs]]
a = 0
b = 1
stiffness = 1e6
rest_length = 0.5
)");
    const Result r =
        run_gust(dir, {"simulate", scene, "--steps", "10000", "--dump",
                       (dir / "state.csv").string(), "--energy", (dir / "energy.csv").string()});
    INFO(r.err);
    CHECK(r.exit_code == 3);
    CHECK_THAT(r.err, Catch::Contains("warning: spring 0 (stiffness 1e+06 N/m) is too stiff"));
    CHECK_THAT(r.err, Catch::Contains("became unstable at step "));
    CHECK_THAT(r.err, Catch::Contains("particle 1 has a non-finite "));
    CHECK(dir.entries() == std::vector<std::string>{"unstable.toml"});
}

TEST_CASE("a full capacity is warned about once and the run goes on", "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("full.toml", R"([simulation]
dt = 0.01
max_particles = 10
[[emitters]]
rate = 1000.0
stop = 1.0
)");
    const std::string dump = (dir / "state.csv").string();
    const Result r = run_gust(dir, {"simulate", scene, "--steps", "50", "--dump", dump});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const auto lines = lines_of(r.err);
    REQUIRE(lines.size() == 2);
    CHECK_THAT(lines[0], Catch::Contains("warning: the particle capacity (10) is full"));
    CHECK_THAT(lines[1], Catch::Contains("10 particles"));
    CHECK_THAT(lines[1], Catch::Contains("spawns dropped"));
    CHECK(lines_of(slurp(dump)).size() == 11);
}

TEST_CASE("usage errors exit 2 and write nothing", "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("drift.toml", kDriftScene);
    const std::string dump = (dir / "state.csv").string();
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Case> cases = {
        {{"simulate"}, "scene is required"},
        {{"simulate", scene, "--steps", "3", "--duration", "1"}, "excludes"},
        {{"simulate", scene, "--precision", "half"}, "half"},
        {{"simulate", scene, "--integrator", "leapfrog"},
         "unknown integrator 'leapfrog' (valid: auto, euler, symplectic_euler, midpoint, rk4, "
         "verlet, boris, implicit_euler)"},
        {{"simulate", scene, "--dt", "0"}, "--dt must be a positive, finite number"},
        {{"simulate", scene, "--dt", "nan"}, "--dt must be a positive, finite number"},
        {{"simulate", scene, "--steps", "-1"}, "--steps must be a whole number >= 0, got '-1'"},
        {{"simulate", scene, "--steps", "1e3"}, "--steps must be a whole number"},
        {{"simulate", scene, "--duration", "-2"}, "--duration must be a finite number"},
        {{"simulate", scene, "--duration", "1e300"}, "--duration 1e+300 is more than 2^53 steps"},
        {{"simulate", scene, "--dt", "1e-300", "--duration", "1"}, "is more than 2^53 steps"},
        {{"simulate", scene, "--threads", "-1"}, "--threads must be a whole number from 0"},
        {{"simulate", scene, "--threads", "257"}, "to 256 (got '257')"},
        {{"simulate", scene, "--frobnicate"}, "frobnicate"},
        {{"simulate", (dir / "missing.toml").string()},
         (dir / "missing.toml").string() + ":1:1: error: cannot read the scene file"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> args = c.args;
        args.push_back("--dump");
        args.push_back(dump);
        if (c.args.size() == 1)
            args = c.args;  // `gust simulate` alone
        const Result r = run_gust(dir, args);
        INFO(c.args.back() << "\n" << r.err);
        CHECK(r.exit_code == 2);
        CHECK_THAT(r.err, Catch::Contains(c.message));
        CHECK_FALSE(fs::exists(dump));
    }
    CHECK(dir.entries() == std::vector<std::string>{"drift.toml"});
}

TEST_CASE("an output file that cannot be written is a runtime failure, exit 1",
          "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("drift.toml", kDriftScene);
    const Result r = run_gust(dir, {"simulate", scene, "--steps", "1", "--dump",
                                    (dir / "no_such_dir" / "state.csv").string()});
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("cannot write"));
}

TEST_CASE("a run saved half way and resumed prints the hash of the run in one go",
          "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("burst.toml", R"([simulation]
dt = 0.01
[[forces]]
type = "gravity"
[[planes]]
normal = [0, 1, 0]
[[emitters]]
shape = "sphere"
position = [0, 1, 0]
radius = 0.5
rate = 200.0
lifetime = [0.1, 0.3]
)");
    const std::string snapshot = (dir / "half.bin").string();
    const Result whole = run_gust(dir, {"simulate", scene, "--steps", "40", "--hash"});
    REQUIRE(whole.exit_code == 0);
    REQUIRE(lines_of(whole.out).size() == 1);
    CHECK_THAT(whole.out, Catch::Matches("0x[0-9a-f]{16}\n"));
    REQUIRE(
        run_gust(dir, {"simulate", scene, "--steps", "25", "--save-state", snapshot}).exit_code ==
        0);
    const Result resumed =
        run_gust(dir, {"simulate", scene, "--steps", "15", "--load-state", snapshot, "--hash"});
    INFO(resumed.err);
    REQUIRE(resumed.exit_code == 0);
    CHECK(resumed.out == whole.out);
    const Result other = run_gust(dir, {"simulate", scene, "--steps", "15", "--precision", "float",
                                        "--load-state", snapshot});
    CHECK(other.exit_code == 2);
    CHECK_THAT(other.err, Catch::Contains("is not a snapshot of this scene at float precision"));
}

namespace {

/// 30 000 particles in one burst over a floor, with drag: enough for World to split a step;
/// `extra` adds keys to the emitter.
std::string crowd_scene(const std::string& extra) {
    return R"([simulation]
dt = 0.005
max_particles = 30000
[[forces]]
type = "gravity"
[[forces]]
type = "drag"
coefficient = 0.001
[[planes]]
normal = [0, 1, 0]
restitution = 0.5
friction = 0.2
[[emitters]]
shape = "box"
position = [0, 1, 0]
half_extents = [1, 0.9, 1]
spread = 3.1
speed = [0, 6]
mass = [0.01, 0.01]
bursts = [{ time = 0.0, count = 30000 }]
)" + extra;
}

}  // namespace

TEST_CASE("the hash of a run is the same on any number of threads", "[game][simulate]") {
    TempDir dir;
    const std::string scene = dir.write("crowd.toml", crowd_scene(""));
    const Result one = run_gust(dir, {"simulate", scene, "--steps", "100", "--hash"});
    REQUIRE(one.exit_code == 0);
    CHECK_THAT(one.out, Catch::Matches("0x[0-9a-f]{16}\n"));
    for (const char* threads : {"2", "3", "0"}) {
        INFO(threads << " threads");
        const Result many =
            run_gust(dir, {"simulate", scene, "--steps", "100", "--hash", "--threads", threads});
        INFO(many.err);
        REQUIRE(many.exit_code == 0);
        CHECK(many.out == one.out);
    }
}

namespace {

/// The rows of an --events file after its header, split into fields.
std::vector<std::vector<std::string>> event_rows(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    const auto lines = lines_of(text);
    for (std::size_t i = 1; i < lines.size(); ++i)
        rows.push_back(split(lines[i]));
    return rows;
}

constexpr const char* kEventsHeader = "step,time,kind,id,x,y,z,vx,vy,vz,nx,ny,nz,collider";

}  // namespace

TEST_CASE("the events file lists a dropped ball's impacts at the closed-form time",
          "[game][simulate][events]") {
    TempDir dir;
    // Dropped from h = 2 m onto a floor that keeps half the speed: the first impact is at
    // t1 = sqrt(2 h / g), the next one 2 k v1 / g after it (v1 = g t1).
    const std::string scene = dir.write("drop.toml", R"([simulation]
dt = 0.01
[[particles]]
position = [0.0, 2.0, 0.0]
[[forces]]
type = "gravity"
acceleration = [0.0, -9.81, 0.0]
[[planes]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
restitution = 0.5
)");
    const std::string events = (dir / "events.csv").string();
    const Result r = run_gust(dir, {"simulate", scene, "--duration", "1.5", "--events", events});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const std::string text = slurp(events);
    CHECK(first_line(text) == kEventsHeader);
    const auto rows = event_rows(text);
    REQUIRE(rows.size() >= 2);
    const double g = 9.81;
    const double t1 = std::sqrt(2.0 * 2.0 / g);
    const double t2 = t1 + 2.0 * 0.5 * g * t1 / g;
    const double expected[2] = {t1, t2};
    for (int k = 0; k < 2; ++k) {
        const auto& f = rows[std::size_t(k)];
        INFO("impact " << k);
        REQUIRE(f.size() == 14);
        CHECK(f[2] == "impact");
        CHECK(f[3] == "0");
        CHECK(std::stod(f[1]) == Approx(expected[k]).margin(1e-9));
        // The step that produced it is the one whose interval holds the time of impact.
        const auto step = std::stoul(f[0]);
        CHECK(double(step - 1) * 0.01 <= std::stod(f[1]));
        CHECK(std::stod(f[1]) <= double(step) * 0.01 + 1e-12);
        CHECK(std::abs(std::stod(f[5])) < 1e-9);  // the contact point is on the floor
        CHECK(std::stod(f[8]) < 0.0);             // falling just before the impact
        CHECK(f[10] == "0");
        CHECK(f[11] == "1");
        CHECK(f[12] == "0");
        CHECK(f[13] == "plane:0");
    }
    CHECK(std::stod(rows[0][8]) == Approx(-g * t1).epsilon(1e-9));
}

TEST_CASE(
    "the events file has a birth and a death row for each particle of a short-lived "
    "emitter",
    "[game][simulate][events]") {
    TempDir dir;
    const std::string scene = dir.write("emit.toml", R"([simulation]
dt = 0.01
[[emitters]]
position = [1.0, 2.0, 3.0]
rate = 100.0
stop = 0.1
speed = [1.0, 1.0]
lifetime = [0.2, 0.2]
)");
    const std::string events = (dir / "events.csv").string();
    const Result r = run_gust(dir, {"simulate", scene, "--steps", "50", "--events", events});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const auto rows = event_rows(slurp(events));
    std::vector<unsigned long> born, died;
    for (const auto& f : rows) {
        REQUIRE(f.size() == 13);  // the empty collider is the last, empty field
        const double t = std::stod(f[1]);
        const auto step = std::stoul(f[0]);
        CHECK(double(step - 1) * 0.01 <= t + 1e-12);
        CHECK(t <= double(step) * 0.01 + 1e-12);
        if (f[2] == "birth") {
            born.push_back(std::stoul(f[3]));
            CHECK(std::stod(f[4]) == 1.0);  // at the point emitter
            CHECK(std::stod(f[5]) == 2.0);
            CHECK(std::stod(f[6]) == 3.0);
            CHECK(std::stod(f[8]) == Approx(1.0));  // speed 1 along +Y
            CHECK(t < 0.1 + 1e-12);
        } else {
            REQUIRE(f[2] == "death");
            died.push_back(std::stoul(f[3]));
            CHECK(t >= 0.2 - 1e-12);
        }
    }
    CHECK(born.size() == 10);  // 100/s for 0.1 s
    std::sort(died.begin(), died.end());
    CHECK(died == born);  // ids 0..9, each born once and dead once by 0.5 s
}

TEST_CASE("the events file is the same bytes on 1 and 2 threads", "[game][simulate][events]") {
    TempDir dir;
    // Lifetimes give deaths, the floor impacts.
    const std::string scene = dir.write("crowd.toml", crowd_scene("lifetime = [0.1, 0.4]\n"));
    const std::string one = (dir / "one.csv").string();
    const std::string two = (dir / "two.csv").string();
    Result r = run_gust(dir, {"simulate", scene, "--steps", "100", "--events", one});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    r = run_gust(dir, {"simulate", scene, "--steps", "100", "--events", two, "--threads", "2"});
    REQUIRE(r.exit_code == 0);
    const std::string a = slurp(one);
    const auto rows = event_rows(a);
    std::size_t kinds[3] = {0, 0, 0};
    for (const auto& f : rows)
        kinds[f[2] == "birth" ? 0 : f[2] == "death" ? 1 : 2] += 1;
    CHECK(kinds[0] == 30000);
    CHECK(kinds[1] == 30000);  // every lifetime is over by 0.5 s
    CHECK(kinds[2] > 100);
    CHECK(a == slurp(two));
}

TEST_CASE("an events file that cannot be written exits 1 naming it and writes nothing else",
          "[game][simulate][events]") {
    TempDir dir;
    const std::string scene = dir.write("drift.toml", kDriftScene);
    const std::string events = (dir / "no_such_dir" / "events.csv").string();
    const Result r = run_gust(dir, {"simulate", scene, "--steps", "1", "--events", events, "--dump",
                                    (dir / "state.csv").string()});
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("cannot write '" + events + "'"));
    CHECK(dir.entries() == std::vector<std::string>{"drift.toml"});
}

TEST_CASE("the help of gust simulate names --events", "[game][simulate][events]") {
    TempDir dir;
    const Result r = run_gust(dir, {"simulate", "--help"});
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("--events"));
}

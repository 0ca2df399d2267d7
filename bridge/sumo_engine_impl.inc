// Shared body of the libsumo and libtraci engines. The including file has included exactly one
// of <libsumo/libsumo.h> or <libsumo/libtraci.h> (they cannot meet in one translation unit) and
// defined `namespace api` and the class name L2D_SUMO_ENGINE_CLASS.
#include "common/error.h"
#include "bridge/sumo_network.h"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <unordered_map>

namespace l2d {
namespace {

/// Sends this process's stderr to a file while SUMO loads, so that SUMO's own error text can be
/// folded into one message instead of being sprayed on the terminal.
class StderrCapture {
public:
    explicit StderrCapture(const std::string& path) : path_(path) {
        std::fflush(stderr);
        saved_ = dup(STDERR_FILENO);
        const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, STDERR_FILENO);
            ::close(fd);
        }
    }
    ~StderrCapture() { restore(); }
    void restore() {
        if (saved_ < 0) return;
        std::fflush(stderr);
        dup2(saved_, STDERR_FILENO);
        ::close(saved_);
        saved_ = -1;
    }
    std::string first_error() const {
        std::ifstream in(path_);
        std::string line;
        while (std::getline(in, line))
            if (line.find("rror") != std::string::npos) return line;
        return "";
    }

private:
    std::string path_;
    int saved_ = -1;
};

}  // namespace

class L2D_SUMO_ENGINE_CLASS final : public Engine {
public:
    explicit L2D_SUMO_ENGINE_CLASS(const EngineOptions& options) : options_(options) {}
    ~L2D_SUMO_ENGINE_CLASS() override { close(); }

    void load(const ScenarioSpec& scenario) override {
        close();
        scenario_ = scenario;
        files_ = write_network_sources(scenario, options_.work_dir);
        write_routes(scenario, files_);
        build_network(files_);
        // SUMO's programs look their XML schemas up under SUMO_HOME; Debian installs them here.
        setenv("SUMO_HOME", "/usr/share/sumo", 0);
        char dt_text[32];
        std::snprintf(dt_text, sizeof dt_text, "%.9g", options_.requested_dt_s);
        std::vector<std::string> cmd{binary(),
                                     "-n", files_.network,
                                     "-r", files_.routes,
                                     "--step-length", dt_text,
                                     "--begin", "0",
                                     "--collision.action", "warn",
                                     "--collision.mingap-factor", "0",
                                     "--time-to-teleport", "-1",
                                     "--seed", std::to_string(options_.seed),
                                     "--no-step-log", "true",
                                     "--duration-log.disable", "true",
                                     "--no-warnings", "true"};
        if (!options_.fcd_output.empty()) {
            cmd.push_back("--fcd-output");
            cmd.push_back(options_.fcd_output);
        }
        if (options_.gui) {
            cmd.push_back("--start");
            cmd.push_back("--quit-on-end");
        }
        cmd.insert(cmd.end(), options_.extra_args.begin(), options_.extra_args.end());
        StderrCapture capture(options_.work_dir + "/sumo-load.log");
        try {
            api::Simulation::start(cmd);
            loaded_ = true;
            version_ = api::Simulation::getVersion().second;
            // Vehicles departing at 0 are inserted during the first step; that state is t = 0.
            api::Simulation::step();
            t0_s_ = api::Simulation::getTime();
            left_road_ = false;
            dt_s_ = api::Simulation::getDeltaT();
        } catch (const std::exception& e) {
            capture.restore();
            const std::string sumo_says = capture.first_error();
            close();
            throw EngineError("SUMO failed to load " + files_.network + ": " +
                              (sumo_says.empty() ? std::string(e.what()) : sumo_says));
        }
        capture.restore();
        try {
            const int inserted = api::Vehicle::getIDCount();
            if (inserted != static_cast<int>(scenario.size()))
                throw EngineError("SUMO inserted " + std::to_string(inserted) + " of " +
                                  std::to_string(scenario.size()) + " vehicles at t = 0 (" + files_.routes + ")");
            index_.clear();
            x0_m_.resize(scenario.size());
            for (std::size_t i = 0; i < scenario.size(); ++i) {
                const VehicleSpec& v = scenario.vehicles[i];
                index_[v.id] = i;
                x0_m_[i] = v.position_m;
                if (v.role != Role::Human) {
                    api::Vehicle::setSpeedMode(v.id, 32);
                    api::Vehicle::setSpeed(v.id, v.speed_mps);
                }
            }
        } catch (const EngineError&) {
            close();
            throw;
        } catch (const std::exception& e) {
            close();
            throw EngineError(std::string("SUMO: ") + e.what());
        }
    }

    double dt_s() const override { return dt_s_; }
    double time_s() const override { return time_s_; }

    void read_state(std::span<VehicleState> states) override {
        try {
            for (std::size_t i = 0; i < states.size(); ++i) {
                const std::string& id = scenario_.vehicles[i].id;
                VehicleState& s = states[i];
                s.position_m = x0_m_[i] + api::Vehicle::getDistance(id);
                s.speed_mps = api::Vehicle::getSpeed(id);
                s.accel_mps2 = api::Vehicle::getAcceleration(id);
                s.fuel_rate_mgps = api::Vehicle::getFuelConsumption(id);
            }
        } catch (const std::exception& e) {
            throw EngineError(std::string("SUMO: reading vehicle state failed: ") + e.what());
        }
    }

    void command_speed(std::size_t i, double speed_mps) override {
        try {
            api::Vehicle::setSpeed(scenario_.vehicles[i].id, speed_mps);
        } catch (const std::exception& e) {
            throw EngineError(std::string("SUMO: setSpeed failed: ") + e.what());
        }
    }

    void step() override {
        try {
            api::Simulation::step();
            time_s_ = api::Simulation::getTime() - t0_s_;
            if (api::Simulation::getArrivedNumber() > 0) left_road_ = true;
            collided_.clear();
            // getCollisions allocates (it returns strings); it is cheap when there are none.
            for (const auto& c : api::Simulation::getCollisions()) {
                auto it = index_.find(c.collider);
                if (it != index_.end()) collided_.push_back(it->second);
            }
        } catch (const std::exception& e) {
            throw EngineError(std::string("SUMO: step failed at t = ") + std::to_string(time_s_) + " s: " + e.what());
        }
    }

    void collisions(std::vector<std::size_t>& followers) override {
        followers.insert(followers.end(), collided_.begin(), collided_.end());
    }

    bool vehicle_left_road() const override { return left_road_; }
    bool has_fuel_model() const override { return true; }
    std::string name() const override { return options_.gui ? "sumo-gui" : "sumo"; }
    std::string version() const override { return version_; }

    void close() override {
        if (!loaded_) return;
        loaded_ = false;
        try {
            api::Simulation::close();
        } catch (const std::exception&) {
            // Closing a simulation that failed to load throws in some states; nothing is left to free.
        }
    }

private:
    std::string binary() const {
        if (!options_.sumo_binary.empty()) return options_.sumo_binary;
        return options_.gui ? "sumo-gui" : "sumo";
    }

    EngineOptions options_;
    ScenarioSpec scenario_;
    SumoFiles files_;
    bool loaded_ = false;
    bool left_road_ = false;
    double t0_s_ = 0.0, dt_s_ = 0.0, time_s_ = 0.0;
    std::string version_;
    std::vector<double> x0_m_;
    std::vector<std::size_t> collided_;
    std::unordered_map<std::string, std::size_t> index_;
};

}  // namespace l2d

// The IMU-thread flags `frlio replay --realtime` and `frlio run` share, bound to the runtime's
// own runtime::ImuThreadParams (the spin window is given in µs on the command line).
#pragma once

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

#include "runtime/runtime_params.hpp"

namespace frlio::apps {

/// Adds --imu-fifo / --no-imu-fifo, --imu-cpu, --imu-spin-us and --keep-cpu-awake; `params` holds
/// the defaults and must outlive parsing. `when` prefixes each help text (e.g. "With --realtime:
/// ").
inline void add_imu_thread_flags(CLI::App* cmd, runtime::ImuThreadParams& params,
                                 const std::string& when) {
  cmd->add_flag("--imu-fifo,!--no-imu-fifo", params.fifo,
                when +
                    "SCHED_FIFO for the IMU thread (default; needs root or CAP_SYS_NICE, a "
                    "refusal is logged and the thread runs normally)");
  cmd->add_option("--imu-cpu", params.cpu,
                  when + "pin the IMU thread to this CPU (-1 = not pinned)")
      ->check(CLI::Range(-1, 1023))
      ->capture_default_str();
  cmd->add_option_function<double>(
         "--imu-spin-us",
         [&params](double us) { params.spin_window_ns = static_cast<int64_t>(us * 1e3); },
         when +
             "the IMU thread polls from this long before each expected sample until it comes (at "
             "most 4x this long after) instead of blocking (0 = block; costs about window/period "
             "of a core: 10 % at 500)")
      ->check(CLI::Range(0.0, 2000.0))
      ->default_str(std::to_string(params.spin_window_ns / 1000));
  cmd->add_flag("--keep-cpu-awake,!--no-keep-cpu-awake", params.keep_cpu_awake,
                when +
                    "keep the IMU thread's CPU (--imu-cpu) from idling with a SCHED_IDLE spinner, "
                    "so wake-ups there never wait for the CPU to leave idle (on a VM: ms); that "
                    "CPU then never idles")
      ->capture_default_str();
}

}  // namespace frlio::apps

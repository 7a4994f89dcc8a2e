#pragma once
// SIGINT / SIGTERM during a long run. The handler only stores the signal number in a
// `volatile std::sig_atomic_t` (async-signal-safe); run loops poll `interrupt_signal()` at points
// where their state is consistent, write a checkpoint and throw `Interrupted`, which `main` turns
// into a one-line message and exit status 128 + signal (130 for SIGINT, 143 for SIGTERM).

#include <stdexcept>
#include <string>

namespace viscol
{
/// Installs the SIGINT and SIGTERM handlers (idempotent). The first signal sets the flag; a
/// second one of the same kind while the flag is still set restores the default action and
/// re-raises it (a stuck run can still be stopped with a second Ctrl-C).
void install_interrupt_handlers();
/// The pending signal number, 0 when none arrived.
int interrupt_signal();
/// Sets the flag as a signal would (tests, forced checkpoints); 0 clears it.
void set_interrupt_signal(int signal);
/// "SIGINT", "SIGTERM" or "signal N".
std::string signal_name(int signal);

/// A run stopped on request after writing its checkpoint: what() is the one-line message that
/// says how to continue.
class Interrupted : public std::runtime_error
{
public:
  Interrupted(const std::string& message, int signal) : std::runtime_error(message), sig(signal) {}
  int signal() const { return sig; }
  int exit_status() const { return 128 + sig; }

private:
  int sig;
};

}  // namespace viscol

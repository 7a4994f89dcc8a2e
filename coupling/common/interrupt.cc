#include "coupling/common/interrupt.h"

#include <csignal>

namespace viscol
{
namespace
{
volatile std::sig_atomic_t pending = 0;

extern "C" void on_signal(int sig)
{
  if (pending == sig)
  {
    // Second signal of the same kind: give up on the checkpoint, default action.
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  pending = sig;
}
}  // namespace

void install_interrupt_handlers()
{
  struct sigaction sa = {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupt_signal() { return pending; }

void set_interrupt_signal(int signal) { pending = signal; }

std::string signal_name(int signal)
{
  if (signal == SIGINT)
    return "SIGINT";
  if (signal == SIGTERM)
    return "SIGTERM";
  return "signal " + std::to_string(signal);
}

}  // namespace viscol

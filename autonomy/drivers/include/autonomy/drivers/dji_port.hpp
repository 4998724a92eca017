#pragma once
// The narrow byte port the DJI driver talks through, injected so the same
// driver runs on a tty, a rig pty, or a scripted fake with a virtual clock.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>

namespace autonomy::drivers {

//! Outcome of one port operation.
enum class PortStatus : std::uint8_t {
  ok,           //!< bytes moved (possibly 0 on a write that was fully buffered)
  would_block,  //!< nothing to read now
  hung_up,      //!< the other end went away (HUP, EIO, ENXIO)
  error,        //!< any other failure
};

//! Result of read or write.
struct PortIo {
  PortStatus status = PortStatus::ok;  //!< what happened
  std::size_t bytes = 0;               //!< bytes read or accepted
};

class DjiPort {
 public:
  virtual ~DjiPort() = default;
  //! Reads what is available without blocking.
  virtual PortIo read(std::span<std::uint8_t> buffer) = 0;
  //! Writes without blocking; a port may buffer what the device cannot take yet.
  virtual PortIo write(std::span<const std::uint8_t> bytes) = 0;
  //! Blocks until bytes may be readable or `timeout` has passed (a fake advances its clock).
  virtual void wait(std::chrono::nanoseconds timeout) = 0;
  //! Like wait(), but also returns when one of `others` (descriptors of other
  //! devices) is readable; true if one is. Ports without descriptors just wait.
  virtual bool wait_also(std::chrono::nanoseconds timeout, std::span<const int> others) {
    (void)others;
    wait(timeout);
    return false;
  }
  //! Monotonic time of this port's clock.
  virtual std::chrono::nanoseconds now() const = 0;
  //! Tries to reopen after a hang-up; true when open again.
  virtual bool reopen() = 0;
};

}  // namespace autonomy::drivers

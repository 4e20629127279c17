// hal::Sonar: fire one transducer of the ring, collect its echo when it is done.
#pragma once

#include <cstdint>

namespace wmaze::hal {

struct SonarEcho {
  std::uint8_t disc = 0;        // transducer number, 0-based (ARCOS SIP numbering)
  std::uint16_t range_mm = 0;   // 0 or the maximum range when nothing echoed
};

class Sonar {
 public:
  // Number of transducers fitted (16 on a P3-DX with front and rear arrays).
  std::uint8_t discs() const { return do_discs(); }
  // Starts a ping on one transducer. A new start abandons the previous one of its array (discs 0-7, 8-15); a
  // port with one echo line (the boards in firmware/ports) abandons any.
  void fire(std::uint8_t disc) { do_fire(disc); }
  // A finished echo, once each (oldest first); false while still ranging or when nothing was fired.
  bool collect(SonarEcho& out) { return do_collect(out); }

 protected:
  Sonar() = default;
  Sonar(const Sonar&) = default;
  Sonar& operator=(const Sonar&) = default;
  ~Sonar() = default;

 private:
  virtual std::uint8_t do_discs() const = 0;
  virtual void do_fire(std::uint8_t disc) = 0;
  virtual bool do_collect(SonarEcho& out) = 0;
};

}  // namespace wmaze::hal

#include "gazed/serial/serial_settings.hpp"

#include <algorithm>
#include <array>

namespace gazed::serial {
namespace {

struct BaudEntry {
  unsigned baud;
  speed_t constant;
};

// Every B-constant of <termios.h> above B0, ascending. The high rates are Linux extensions.
// One rate a line, as the #ifdef lines must be.
// clang-format off
constexpr auto kBaudTable = std::to_array<BaudEntry>({
    {50, B50},
    {75, B75},
    {110, B110},
    {134, B134},
    {150, B150},
    {200, B200},
    {300, B300},
    {600, B600},
    {1200, B1200},
    {1800, B1800},
    {2400, B2400},
    {4800, B4800},
    {9600, B9600},
    {19200, B19200},
    {38400, B38400},
#ifdef B57600
    {57600, B57600},
#endif
#ifdef B115200
    {115200, B115200},
#endif
#ifdef B230400
    {230400, B230400},
#endif
#ifdef B460800
    {460800, B460800},
#endif
#ifdef B500000
    {500000, B500000},
#endif
#ifdef B576000
    {576000, B576000},
#endif
#ifdef B921600
    {921600, B921600},
#endif
#ifdef B1000000
    {1000000, B1000000},
#endif
#ifdef B1152000
    {1152000, B1152000},
#endif
#ifdef B1500000
    {1500000, B1500000},
#endif
#ifdef B2000000
    {2000000, B2000000},
#endif
#ifdef B2500000
    {2500000, B2500000},
#endif
#ifdef B3000000
    {3000000, B3000000},
#endif
#ifdef B3500000
    {3500000, B3500000},
#endif
#ifdef B4000000
    {4000000, B4000000},
#endif
});
// clang-format on

tcflag_t size_flag(int data_bits) {
  switch (data_bits) {
    case 5: return CS5;
    case 6: return CS6;
    case 7: return CS7;
    default: return CS8;
  }
}

int data_bits_of(tcflag_t cflag) {
  switch (cflag & CSIZE) {
    case CS5: return 5;
    case CS6: return 6;
    case CS7: return 7;
    default: return 8;
  }
}

Parity parity_of(tcflag_t cflag) {
  if ((cflag & PARENB) == 0) return Parity::none;
  return (cflag & PARODD) != 0 ? Parity::odd : Parity::even;
}

FlowControl flow_control_of(const termios& tio) {
  if ((tio.c_cflag & CRTSCTS) != 0) return FlowControl::rtscts;
  if ((tio.c_iflag & (IXON | IXOFF)) == (IXON | IXOFF)) return FlowControl::xonxoff;
  return FlowControl::none;
}

char parity_letter(Parity parity) {
  switch (parity) {
    case Parity::even: return 'E';
    case Parity::odd: return 'O';
    case Parity::none: break;
  }
  return 'N';
}

std::string rate_text(std::optional<unsigned> baud) {
  return baud ? std::to_string(*baud) : std::string("(not a standard rate)");
}

}  // namespace

std::optional<speed_t> baud_constant(unsigned baud) {
  const auto* it = std::find_if(kBaudTable.begin(), kBaudTable.end(),
                                [baud](const BaudEntry& e) { return e.baud == baud; });
  if (it == kBaudTable.end()) return std::nullopt;
  return it->constant;
}

std::optional<unsigned> baud_from_constant(speed_t constant) {
  const auto* it = std::find_if(kBaudTable.begin(), kBaudTable.end(),
                                [constant](const BaudEntry& e) { return e.constant == constant; });
  if (it == kBaudTable.end()) return std::nullopt;
  return it->baud;
}

std::vector<std::string> validate(const SerialSettings& settings) {
  std::vector<std::string> errors;
  if (!baud_constant(settings.baud)) {
    errors.push_back("baud: " + std::to_string(settings.baud) +
                     " is not a standard rate (50, 75, 110, ... 9600, 19200, 38400, 57600, "
                     "115200, ... 4000000)");
  }
  if (settings.data_bits < 5 || settings.data_bits > 8) {
    errors.push_back("data_bits: " + std::to_string(settings.data_bits) + " is not in 5..8");
  }
  if (settings.stop_bits != 1 && settings.stop_bits != 2) {
    errors.push_back("stop_bits: " + std::to_string(settings.stop_bits) + " is not 1 or 2");
  }
  switch (settings.parity) {
    case Parity::none:
    case Parity::even:
    case Parity::odd: break;
    default:
      errors.push_back("parity: value " + std::to_string(static_cast<int>(settings.parity)) +
                       " is not none, even or odd");
  }
  switch (settings.flow_control) {
    case FlowControl::none:
    case FlowControl::rtscts:
    case FlowControl::xonxoff: break;
    default:
      errors.push_back("flow_control: value " +
                       std::to_string(static_cast<int>(settings.flow_control)) +
                       " is not none, rtscts or xonxoff");
  }
  return errors;
}

bool to_termios(const SerialSettings& settings, termios& tio) {
  if (!validate(settings).empty()) return false;
  termios out = tio;
  cfmakeraw(&out);  // no echo, no canonical mode, no signals, no CR/LF translation, CS8
  out.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS);
  out.c_cflag |= size_flag(settings.data_bits) | CLOCAL | CREAD;
  out.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY | INPCK | IGNPAR | PARMRK);
  switch (settings.parity) {
    case Parity::even: out.c_cflag |= PARENB; break;
    case Parity::odd: out.c_cflag |= PARENB | PARODD; break;
    case Parity::none: break;
  }
  // A byte that fails the parity check is read as NUL (no IGNPAR, no PARMRK): the codec then
  // rejects the frame it belongs to.
  if (settings.parity != Parity::none) out.c_iflag |= INPCK;
  if (settings.stop_bits == 2) out.c_cflag |= CSTOPB;
  switch (settings.flow_control) {
    case FlowControl::rtscts: out.c_cflag |= CRTSCTS; break;
    case FlowControl::xonxoff: out.c_iflag |= IXON | IXOFF; break;
    case FlowControl::none: break;
  }
  out.c_cc[VMIN] = 1;
  out.c_cc[VTIME] = 0;
  const speed_t speed = *baud_constant(settings.baud);
  if (cfsetispeed(&out, speed) != 0 || cfsetospeed(&out, speed) != 0) return false;
  tio = out;
  return true;
}

std::vector<std::string> compare_termios(const SerialSettings& settings, const termios& tio) {
  std::vector<std::string> diffs;
  const auto differ = [&diffs](std::string_view field, const std::string& asked,
                               const std::string& has) {
    if (asked != has) {
      diffs.push_back(std::string(field) + ": asked " + asked + ", device has " + has);
    }
  };
  differ("baud (output)", std::to_string(settings.baud),
         rate_text(baud_from_constant(cfgetospeed(&tio))));
  differ("baud (input)", std::to_string(settings.baud),
         rate_text(baud_from_constant(cfgetispeed(&tio))));
  differ("data_bits", std::to_string(settings.data_bits),
         std::to_string(data_bits_of(tio.c_cflag)));
  differ("parity", std::string(to_string(settings.parity)),
         std::string(to_string(parity_of(tio.c_cflag))));
  differ("stop_bits", std::to_string(settings.stop_bits),
         std::to_string((tio.c_cflag & CSTOPB) != 0 ? 2 : 1));
  differ("flow_control", std::string(to_string(settings.flow_control)),
         std::string(to_string(flow_control_of(tio))));
  const bool raw = (tio.c_lflag & (ICANON | ECHO | ISIG | IEXTEN)) == 0 &&
                   (tio.c_oflag & OPOST) == 0 &&
                   (tio.c_iflag & (ICRNL | INLCR | IGNCR | ISTRIP)) == 0;
  differ("raw mode", "yes", raw ? "yes" : "no");
  return diffs;
}

std::string describe(const SerialSettings& settings) {
  std::string out = std::to_string(settings.baud);
  out += ' ';
  out += std::to_string(settings.data_bits);
  out += parity_letter(settings.parity);
  out += std::to_string(settings.stop_bits);
  out += ' ';
  out += to_string(settings.flow_control);
  return out;
}

}  // namespace gazed::serial

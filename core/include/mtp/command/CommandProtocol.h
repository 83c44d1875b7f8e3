#pragma once
// The command issuing protocols of chapter 6.

namespace mtp {

/// Command issuing protocol (§ "Command Issuing Protocols"): the hybrid protocol (target steps +
/// the fine remainder as the loop's reference, Fig 6.6) or the embedded digital code (eq. 6.3).
enum class CommandProtocol { Hybrid, DigitalCode };

}  // namespace mtp

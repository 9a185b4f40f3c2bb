#include "imuwb/link/types.hpp"

#include <mutex>

namespace imuwb::link {

const char* to_string(LinkState s) noexcept {
    switch (s) {
        case LinkState::Closed:
            return "closed";
        case LinkState::Opening:
            return "opening";
        case LinkState::Detecting:
            return "detecting";
        case LinkState::Streaming:
            return "streaming";
        case LinkState::Reconnecting:
            return "reconnecting";
        case LinkState::Error:
            return "error";
    }
    return "?";
}

const char* to_string(LinkError::Kind k) noexcept {
    switch (k) {
        case LinkError::Kind::PermissionDenied:
            return "permission denied";
        case LinkError::Kind::PortBusy:
            return "port busy";
        case LinkError::Kind::NotFound:
            return "not found";
        case LinkError::Kind::Timeout:
            return "timeout";
        case LinkError::Kind::DeviceError:
            return "device error";
        case LinkError::Kind::Disconnected:
            return "disconnected";
        case LinkError::Kind::Stalled:
            return "stalled";
        case LinkError::Kind::Recording:
            return "recording error";
        case LinkError::Kind::Other:
            return "error";
    }
    return "?";
}

void registerLinkMetaTypes() {
    static std::once_flag once;
    std::call_once(once, [] {
        qRegisterMetaType<PortInfo>("imuwb::link::PortInfo");
        qRegisterMetaType<QList<PortInfo>>("QList<imuwb::link::PortInfo>");
        qRegisterMetaType<DeviceIdentity>("imuwb::link::DeviceIdentity");
        qRegisterMetaType<DeviceConfig>("imuwb::link::DeviceConfig");
        qRegisterMetaType<Health>("imuwb::link::Health");
        qRegisterMetaType<LinkState>("imuwb::link::LinkState");
        qRegisterMetaType<LinkError>("imuwb::link::LinkError");
        qRegisterMetaType<CompensationRequest>("imuwb::link::CompensationRequest");
        qRegisterMetaType<CompensationReport>("imuwb::link::CompensationReport");
    });
}

}  // namespace imuwb::link

// ThreadSanitizer suppressions compiled into the link tests (only under -fsanitize=thread).
// Qt and GLib are not built with TSan, so TSan cannot see their internal synchronisation: GLib's
// wake-up eventfd, created in the link thread's event loop and written by the thread posting to
// it, is reported as a race on a file descriptor, and a QMetaCallEvent allocated by Qt in one
// thread and deleted by Qt in the other as a race on the heap. Only intercepted calls made from
// inside those two libraries are suppressed; the link's own hand-offs (Mailbox and Outbox in
// both directions, SpscRing, the abort flag) are std::mutex and std::atomic, which TSan checks.
#include "sanitizers.hpp"

#if defined(IMUWB_UNDER_TSAN)
extern "C" const char* __tsan_default_suppressions();
extern "C" const char* __tsan_default_suppressions() {
    return "called_from_lib:libglib-2.0.so.0\n"
           "called_from_lib:libQt6Core.so.6\n"
           // The event QMetaObject::invokeMethod allocates inside Qt (freed by Qt in the
           // receiving thread): only accesses made inside QMetaMethod::invoke match.
           "race:QMetaMethod::invoke\n";
}
#endif

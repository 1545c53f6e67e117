// Cairo's toy text API keeps fontconfig's patterns and configuration in process-wide
// caches that are never freed; LeakSanitizer (UAVPLAN_SANITIZE builds) would report them
// as leaks at exit. They are not ours, so they are suppressed by library name. The hook
// is only read by LeakSanitizer; other builds ignore it.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }

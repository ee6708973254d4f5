// LeakSanitizer default suppressions for test_render (used only in HYBRIDNAV_SANITIZE builds).
// Mesa's OSMesa keeps a small framebuffer record per context that OSMesaDestroyContext never frees
// (about 100 bytes each, allocated in OSMesaMakeCurrent); it is not ours to fix.

extern "C" const char* __lsan_default_suppressions();  // NOLINT: the LSan hook has this exact name

extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

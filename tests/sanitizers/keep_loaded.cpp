// Preloaded into every test under the asan preset: dlclose does nothing, so a library stays
// mapped until exit. Mesa unloads its driver (dri/swrast_dri.so) in eglTerminate while the
// driver's globals still point at two of its allocations; LeakSanitizer would then report
// them with the frames in an "<unknown module>" that no suppression can name.
extern "C" int dlclose(void*) { return 0; }

/* Loading an FMU binary from the C drivers of fmu_test/c (bench_fmu_driver, fmu_run,
 * fmu_stress_<FMU>, fmu3_stress_<FMU>): open the shared library, look its functions up by
 * name, close it. dlopen/dlsym, or LoadLibrary/GetProcAddress on Windows (fmu_run.exe of the
 * win64 build). A binary that cannot be loaded, or lacks a function, ends the driver with
 * exit status 2 and a message naming the tool, the file or the function.
 *
 * Fmi2Api is the whole FMI 2.0 co-simulation API of one binary, for the FMI 2 drivers:
 * fmi2_api_load() fills it. The FMI 3 driver binds its own table with fmu_lib_bind().
 * Header-only (static functions); include it after the FMI headers it needs. */
#ifndef FMU_LOADER_H
#define FMU_LOADER_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE FmuLib;
static inline FmuLib fmu_lib_dlopen(const char *path) { return LoadLibraryA(path); }
static inline void *fmu_lib_dlsym(FmuLib lib, const char *name)
{
    FARPROC p = GetProcAddress(lib, name);
    void *q;
    memcpy(&q, &p, sizeof q);   /* function to object pointer, as dlsym returns it */
    return q;
}
static inline const char *fmu_lib_error(void) { return "LoadLibrary/GetProcAddress failed"; }
static inline void fmu_lib_close(FmuLib lib) { FreeLibrary(lib); }
#else
#include <dlfcn.h>
typedef void *FmuLib;
static inline FmuLib fmu_lib_dlopen(const char *path)
{
    return dlopen(path, RTLD_NOW | RTLD_LOCAL);
}
static inline void *fmu_lib_dlsym(FmuLib lib, const char *name) { return dlsym(lib, name); }
static inline const char *fmu_lib_error(void)
{
    const char *e = dlerror();
    return e ? e : "unknown error";
}
static inline void fmu_lib_close(FmuLib lib) { dlclose(lib); }
#endif

/* The binary at path, or exit(2) with "<tool>: cannot load <path>: <reason>". */
static inline FmuLib fmu_lib_open(const char *tool, const char *path)
{
    FmuLib lib = fmu_lib_dlopen(path);
    if (!lib) {
        fprintf(stderr, "%s: cannot load %s: %s\n", tool, path, fmu_lib_error());
        exit(2);
    }
    return lib;
}

/* Stores the function `name` of lib into *slot (the address of a function pointer), or
 * exit(2) with "<tool>: <name> not exported". The lookup gives an object pointer and the FMI
 * types are function pointers: copied bytewise, as POSIX suggests (ISO C leaves that cast
 * undefined). */
static inline void fmu_lib_bind(const char *tool, FmuLib lib, const char *name, void *slot)
{
    void *p = fmu_lib_dlsym(lib, name);
    if (!p) {
        fprintf(stderr, "%s: %s not exported: %s\n", tool, name, fmu_lib_error());
        exit(2);
    }
    memcpy(slot, &p, sizeof p);
}

#ifdef fmi2Functions_h
typedef struct Fmi2Api {
    FmuLib lib;
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetDebugLoggingTYPE *set_debug_logging;
    fmi2SetupExperimentTYPE *setup_experiment;
    fmi2EnterInitializationModeTYPE *enter_init;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2TerminateTYPE *terminate;
    fmi2ResetTYPE *reset;
    fmi2GetRealTYPE *get_real;
    fmi2GetIntegerTYPE *get_integer;
    fmi2GetBooleanTYPE *get_boolean;
    fmi2GetStringTYPE *get_string;
    fmi2SetRealTYPE *set_real;
    fmi2SetIntegerTYPE *set_integer;
    fmi2SetBooleanTYPE *set_boolean;
    fmi2SetStringTYPE *set_string;
    fmi2GetFMUstateTYPE *get_state;
    fmi2SetFMUstateTYPE *set_state;
    fmi2FreeFMUstateTYPE *free_state;
    fmi2SerializedFMUstateSizeTYPE *serialized_size;
    fmi2SerializeFMUstateTYPE *serialize;
    fmi2DeSerializeFMUstateTYPE *deserialize;
    fmi2GetDirectionalDerivativeTYPE *directional_derivative;
    fmi2SetRealInputDerivativesTYPE *set_input_derivatives;
    fmi2GetRealOutputDerivativesTYPE *get_output_derivatives;
    fmi2DoStepTYPE *do_step;
    fmi2CancelStepTYPE *cancel_step;
    fmi2GetStatusTYPE *get_status;
    fmi2GetRealStatusTYPE *get_real_status;
    fmi2GetIntegerStatusTYPE *get_integer_status;
    fmi2GetBooleanStatusTYPE *get_boolean_status;
    fmi2GetStringStatusTYPE *get_string_status;
} Fmi2Api;

/* Opens the binary at path and binds every function of the FMI 2.0 co-simulation API. */
static inline void fmi2_api_load(const char *tool, const char *path, Fmi2Api *a)
{
#define FMI2_BIND(field, name) fmu_lib_bind(tool, a->lib, name, &a->field)
    a->lib = fmu_lib_open(tool, path);
    FMI2_BIND(instantiate, "fmi2Instantiate");
    FMI2_BIND(free_instance, "fmi2FreeInstance");
    FMI2_BIND(set_debug_logging, "fmi2SetDebugLogging");
    FMI2_BIND(setup_experiment, "fmi2SetupExperiment");
    FMI2_BIND(enter_init, "fmi2EnterInitializationMode");
    FMI2_BIND(exit_init, "fmi2ExitInitializationMode");
    FMI2_BIND(terminate, "fmi2Terminate");
    FMI2_BIND(reset, "fmi2Reset");
    FMI2_BIND(get_real, "fmi2GetReal");
    FMI2_BIND(get_integer, "fmi2GetInteger");
    FMI2_BIND(get_boolean, "fmi2GetBoolean");
    FMI2_BIND(get_string, "fmi2GetString");
    FMI2_BIND(set_real, "fmi2SetReal");
    FMI2_BIND(set_integer, "fmi2SetInteger");
    FMI2_BIND(set_boolean, "fmi2SetBoolean");
    FMI2_BIND(set_string, "fmi2SetString");
    FMI2_BIND(get_state, "fmi2GetFMUstate");
    FMI2_BIND(set_state, "fmi2SetFMUstate");
    FMI2_BIND(free_state, "fmi2FreeFMUstate");
    FMI2_BIND(serialized_size, "fmi2SerializedFMUstateSize");
    FMI2_BIND(serialize, "fmi2SerializeFMUstate");
    FMI2_BIND(deserialize, "fmi2DeSerializeFMUstate");
    FMI2_BIND(directional_derivative, "fmi2GetDirectionalDerivative");
    FMI2_BIND(set_input_derivatives, "fmi2SetRealInputDerivatives");
    FMI2_BIND(get_output_derivatives, "fmi2GetRealOutputDerivatives");
    FMI2_BIND(do_step, "fmi2DoStep");
    FMI2_BIND(cancel_step, "fmi2CancelStep");
    FMI2_BIND(get_status, "fmi2GetStatus");
    FMI2_BIND(get_real_status, "fmi2GetRealStatus");
    FMI2_BIND(get_integer_status, "fmi2GetIntegerStatus");
    FMI2_BIND(get_boolean_status, "fmi2GetBooleanStatus");
    FMI2_BIND(get_string_status, "fmi2GetStringStatus");
#undef FMI2_BIND
}
#endif

#endif

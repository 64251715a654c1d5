/* ShaftLoad: a test FMU (FMI 2.0 Co-Simulation) for OSP port connections.
 *
 * One shaft with a speed-dependent torque, T = T0 + k * omega: with k = 0 a constant
 * driving torque (a stand-in rotor), with k > 0 a linear load (a stand-in generator).
 * It has no state, so a communication step only re-evaluates the output; the tests
 * use it to close a loop through the gear stage's OSP mechanical ports and compare
 * the result with the closed-form steady state.
 *
 * Built by tests/python/conftest.py against the FMI 2.0 headers that FMPy ships.
 */
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

enum { VR_T0, VR_K, VR_OMEGA, VR_TORQUE, VR_COUNT };

typedef struct {
    fmi2Real values[VR_COUNT];
    fmi2CallbackFunctions callbacks;
    fmi2String name;
} Instance;

static void update(Instance *s) {
    s->values[VR_TORQUE] = s->values[VR_T0] + s->values[VR_K] * s->values[VR_OMEGA];
}

static fmi2Status refuse(Instance *s, const char *message) {
    if (s && s->callbacks.logger)
        s->callbacks.logger(s->callbacks.componentEnvironment, s->name, fmi2Error,
                            "logStatusError", "%s", message);
    return fmi2Error;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String location, const fmi2CallbackFunctions *callbacks,
                              fmi2Boolean visible, fmi2Boolean logging) {
    (void)location; (void)visible; (void)logging;
    if (type != fmi2CoSimulation || !guid || strcmp(guid, "{7d1b8a52-3f0e-4c55-9a8e-0b6a3d2f1c47}"))
        return NULL;
    Instance *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    if (callbacks) s->callbacks = *callbacks;
    s->name = name;
    update(s);
    return s;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)c; (void)on; (void)n; (void)cat; return fmi2OK;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_defined, fmi2Real tol,
                               fmi2Real start, fmi2Boolean stop_defined, fmi2Real stop) {
    (void)c; (void)tol_defined; (void)tol; (void)start; (void)stop_defined; (void)stop;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { update(c); return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) {
    Instance *s = c;
    memset(s->values, 0, sizeof s->values);
    update(s);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Instance *s = c;
    for (size_t i = 0; i < n; i++)
        if (vr[i] >= VR_COUNT) return refuse(s, "unknown value reference");
    for (size_t i = 0; i < n; i++) v[i] = s->values[vr[i]];
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Instance *s = c;
    for (size_t i = 0; i < n; i++)
        if (vr[i] >= VR_TORQUE) return refuse(s, "only T0, k and omega can be set");
    for (size_t i = 0; i < n; i++) s->values[vr[i]] = v[i];
    update(s);
    return fmi2OK;
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    (void)t; (void)h; (void)no_prior; update(c); return fmi2OK;
}

#define UNSUPPORTED(call) { (void)c; return refuse(c, #call " is not supported"); }
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) { (void)vr; (void)n; (void)v; UNSUPPORTED(fmi2GetInteger) }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) { (void)vr; (void)n; (void)v; UNSUPPORTED(fmi2GetBoolean) }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { (void)vr; (void)n; (void)v; UNSUPPORTED(fmi2GetString) }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) { (void)vr; (void)n; (void)v; UNSUPPORTED(fmi2SetInteger) }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { (void)vr; (void)n; (void)v; UNSUPPORTED(fmi2SetBoolean) }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { (void)vr; (void)n; (void)v; UNSUPPORTED(fmi2SetString) }
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *st) { (void)st; UNSUPPORTED(fmi2GetFMUstate) }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate st) { (void)st; UNSUPPORTED(fmi2SetFMUstate) }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *st) { (void)st; UNSUPPORTED(fmi2FreeFMUstate) }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate st, size_t *n) { (void)st; (void)n; UNSUPPORTED(fmi2SerializedFMUstateSize) }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate st, fmi2Byte b[], size_t n) { (void)st; (void)b; (void)n; UNSUPPORTED(fmi2SerializeFMUstate) }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *st) { (void)b; (void)n; (void)st; UNSUPPORTED(fmi2DeSerializeFMUstate) }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference z[], size_t nz, const fmi2Real dv[], fmi2Real dz[]) { (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz; UNSUPPORTED(fmi2GetDirectionalDerivative) }
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]) { (void)vr; (void)n; (void)o; (void)v; UNSUPPORTED(fmi2SetRealInputDerivatives) }
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]) { (void)vr; (void)n; (void)o; (void)v; UNSUPPORTED(fmi2GetRealOutputDerivatives) }
fmi2Status fmi2CancelStep(fmi2Component c) UNSUPPORTED(fmi2CancelStep)
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) { (void)k; (void)v; UNSUPPORTED(fmi2GetStatus) }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) { (void)k; (void)v; UNSUPPORTED(fmi2GetRealStatus) }
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v) { (void)k; (void)v; UNSUPPORTED(fmi2GetIntegerStatus) }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) { (void)k; (void)v; UNSUPPORTED(fmi2GetBooleanStatus) }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v) { (void)k; (void)v; UNSUPPORTED(fmi2GetStringStatus) }

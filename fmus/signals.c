/* The FMI 2.0 binary of a pythonfmu FMU that serves the per-step Real calls in C.
 *
 * The FMU's binaries/<platform>/<modelIdentifier>.so is this library; pythonfmu's own binary sits
 * beside it as <modelIdentifier>.pythonfmu.so, loaded privately (RTLD_LOCAL) on the first
 * fmi2Instantiate. Every FMI function is pythonfmu's, called through, except that once an instance
 * has left Initialization Mode its input and output Reals are read and written in a buffer here:
 * fmi2SetReal of inputs and fmi2GetReal of inputs and outputs run no Python, and fmi2DoStep calls
 * the slave's do_step itself (pythonfmu's C++ layer left out). The slave shares the buffer (a
 * numpy view over it): it reads its inputs from it in doStep and writes its outputs to it. In
 * Instantiated and Initialization Mode every call goes to pythonfmu, so parameters, start values
 * and initial outputs keep the slave's own behaviour, and the slave copies inputs and outputs into
 * the buffer when it leaves Initialization Mode.
 *
 * The slave claims the buffer while pythonfmu constructs it, inside fmi2Instantiate (or
 * fmi2Reset, which constructs a new slave): hvfmu_signals_claim names the input and output
 * ranges of value references, hands over the slave's do_step and log queue and returns the
 * buffer. A slave that does not claim one (a build switched off, HVFMU_COMPILED=0) leaves this
 * library a plain pass-through.
 *
 * FMI types come from the Modelica Association's fmi2FunctionTypes.h (2-clause BSD), included
 * from fmpy's copy at build time.
 */
#define _GNU_SOURCE /* dladdr */

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"

#define EXPORT __attribute__((visibility("default")))
#define INNER_SUFFIX ".pythonfmu.so"
#define SPLIT_MAX 64 /* value references of one mixed call split on the stack */

#define INNER_FUNCTIONS(X)                                                                     \
    X(SetDebugLogging) X(Instantiate) X(FreeInstance) X(SetupExperiment)                       \
    X(EnterInitializationMode) X(ExitInitializationMode) X(Terminate) X(Reset) X(GetReal)      \
    X(GetInteger) X(GetBoolean) X(GetString) X(SetReal) X(SetInteger) X(SetBoolean)            \
    X(SetString) X(GetFMUstate) X(SetFMUstate) X(FreeFMUstate) X(SerializedFMUstateSize)       \
    X(SerializeFMUstate) X(DeSerializeFMUstate) X(GetDirectionalDerivative)                    \
    X(SetRealInputDerivatives) X(GetRealOutputDerivatives) X(DoStep) X(CancelStep)             \
    X(GetStatus) X(GetRealStatus) X(GetIntegerStatus) X(GetBooleanStatus) X(GetStringStatus)

#define DECLARE(name) fmi2##name##TYPE *name;
static struct { INNER_FUNCTIONS(DECLARE) } inner;
#undef DECLARE

static pthread_once_t loaded = PTHREAD_ONCE_INIT;
static char load_error[2 * 4096 + 256]; /* why pythonfmu's binary is not usable, or empty */

/* The few Python C API functions fmi2DoStep calls, found in the process when a slave claims a
 * buffer (Python is running then; pythonfmu's binary resolves the same symbols there). */
typedef struct _object PyObject;
static struct {
    int (*GILState_Ensure)(void);
    void (*GILState_Release)(int);
    PyObject *(*Float_FromDouble)(double);
    PyObject *(*Vectorcall)(PyObject *, PyObject *const *, size_t, PyObject *);
    int (*Object_IsTrue)(PyObject *);
    void (*DecRef)(PyObject *);
    long (*List_Size)(PyObject *);
    void (*Err_Print)(void);
} py;
static pthread_once_t python_found = PTHREAD_ONCE_INIT;
static int python_ok;

static void find_python(void) {
#define FIND(field, symbol)                                                                    \
    *(void **)&py.field = dlsym(RTLD_DEFAULT, #symbol);                                        \
    if (!py.field) return;
    FIND(GILState_Ensure, PyGILState_Ensure) FIND(GILState_Release, PyGILState_Release)
    FIND(Float_FromDouble, PyFloat_FromDouble) FIND(Vectorcall, PyObject_Vectorcall)
    FIND(Object_IsTrue, PyObject_IsTrue) FIND(DecRef, Py_DecRef) FIND(List_Size, PyList_Size)
    FIND(Err_Print, PyErr_Print)
#undef FIND
    python_ok = 1;
}

typedef struct {
    fmi2Component inner;
    fmi2Real *buffer;        /* inputs, then outputs; NULL until claimed */
    unsigned input_start, input_stop, output_start, output_stop;
    int direct;              /* claimed and out of Initialization Mode: Reals served here */
    PyObject *step;          /* the slave's do_step and log queue (the slave keeps them alive) */
    PyObject *log_queue;
    fmi2Real last_time;      /* fmi2LastSuccessfulTime and fmi2Terminated of steps taken here */
    fmi2Boolean terminated;
} Instance;

static __thread Instance *constructing; /* the instance whose slave pythonfmu constructs */

static void load_inner(void) {
    Dl_info self;
    char path[4096];
    if (!dladdr(&loaded, &self) || !self.dli_fname) {
        snprintf(load_error, sizeof load_error, "cannot locate its own library");
        return;
    }
    size_t length = strlen(self.dli_fname);
    if (length < 3 || length + sizeof INNER_SUFFIX > sizeof path) {
        snprintf(load_error, sizeof load_error, "library path too long: %.4000s", self.dli_fname);
        return;
    }
    memcpy(path, self.dli_fname, length - 3); /* strip ".so" */
    strcpy(path + length - 3, INNER_SUFFIX);
    void *handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        snprintf(load_error, sizeof load_error, "cannot load %.4096s", dlerror());
        return;
    }
#define RESOLVE(name)                                                                          \
    *(void **)&inner.name = dlsym(handle, "fmi2" #name);                                      \
    if (!inner.name) {                                                                         \
        snprintf(load_error, sizeof load_error, "%.4096s has no fmi2" #name, path);           \
        return;                                                                                \
    }
    INNER_FUNCTIONS(RESOLVE)
#undef RESOLVE
}

EXPORT fmi2Real *hvfmu_signals_claim(unsigned input_start, unsigned input_stop,
                                     unsigned output_start, unsigned output_stop,
                                     PyObject *step, PyObject *log_queue) {
    Instance *instance = constructing;
    if (!instance || input_stop < input_start || output_stop < output_start) return NULL;
    pthread_once(&python_found, find_python);
    instance->step = python_ok && step && log_queue ? step : NULL;
    instance->log_queue = instance->step ? log_queue : NULL;
    size_t count = (input_stop - input_start) + (output_stop - output_start);
    fmi2Real *buffer = calloc(count ? count : 1, sizeof *buffer);
    if (!buffer) return NULL;
    free(instance->buffer);
    instance->buffer = buffer;
    instance->input_start = input_start;
    instance->input_stop = input_stop;
    instance->output_start = output_start;
    instance->output_stop = output_stop;
    return buffer;
}

/* The buffer slot of a value reference, or NULL; inputs only when `writable`. */
static fmi2Real *slot(const Instance *c, fmi2ValueReference vr, int writable) {
    if (vr >= c->input_start && vr < c->input_stop) return c->buffer + (vr - c->input_start);
    if (!writable && vr >= c->output_start && vr < c->output_stop)
        return c->buffer + (c->input_stop - c->input_start) + (vr - c->output_start);
    return NULL;
}

EXPORT const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                     fmi2String resources, const fmi2CallbackFunctions *callbacks,
                                     fmi2Boolean visible, fmi2Boolean logging) {
    pthread_once(&loaded, load_inner);
    if (load_error[0]) {
        if (callbacks && callbacks->logger) { /* the message is a format: every % doubled */
            char message[2 * sizeof load_error + 32] = "fmi2Instantiate: ";
            char *end = message + strlen(message);
            for (const char *c = load_error; *c; c++) {
                if (*c == '%') *end++ = '%';
                *end++ = *c;
            }
            *end = '\0';
            callbacks->logger(callbacks->componentEnvironment, name, fmi2Error, "logError",
                              message);
        }
        return NULL;
    }
    Instance *instance = calloc(1, sizeof *instance);
    if (!instance) return NULL;
    constructing = instance;
    instance->inner = inner.Instantiate(name, type, guid, resources, callbacks, visible, logging);
    constructing = NULL;
    if (!instance->inner) {
        free(instance->buffer);
        free(instance);
        return NULL;
    }
    return instance;
}

EXPORT void fmi2FreeInstance(fmi2Component c) {
    Instance *instance = c;
    if (!instance) return;
    inner.FreeInstance(instance->inner);
    free(instance->buffer);
    free(instance);
}

EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *instance = c;
    fmi2Status status = inner.ExitInitializationMode(instance->inner);
    instance->direct = instance->buffer && status <= fmi2Warning;
    return status;
}

EXPORT fmi2Status fmi2Reset(fmi2Component c) {
    Instance *instance = c;
    fmi2Real *previous = instance->buffer; /* the old slave's, until pythonfmu releases it */
    instance->buffer = NULL;
    instance->direct = 0;
    instance->step = instance->log_queue = NULL;
    instance->last_time = 0.0;
    instance->terminated = fmi2False;
    constructing = instance; /* pythonfmu constructs a new slave, which may claim anew */
    fmi2Status status = inner.Reset(instance->inner);
    constructing = NULL;
    free(previous);
    return status;
}

/* A call with some value references served here and the others by pythonfmu: those go in one
 * call, in their order. */
static fmi2Status split(Instance *c, const fmi2ValueReference vr[], size_t nvr,
                        fmi2Real value[], const fmi2Real given[]) {
    struct Other { fmi2ValueReference ref; fmi2Real value; size_t position; };
    struct Other local[SPLIT_MAX] = {{0, 0.0, 0}};
    struct Other *other = nvr <= SPLIT_MAX ? local : malloc(nvr * sizeof *other);
    fmi2ValueReference refs[SPLIT_MAX];
    fmi2Real values[SPLIT_MAX];
    if (!other) return fmi2Error;
    size_t others = 0;
    for (size_t i = 0; i < nvr; i++) {
        fmi2Real *s = slot(c, vr[i], given != NULL);
        if (s && given) *s = given[i];
        else if (s) value[i] = *s;
        else other[others++] = (struct Other){vr[i], given ? given[i] : 0.0, i};
    }
    fmi2Status status = fmi2OK;
    for (size_t done = 0; done < others && status <= fmi2Warning; done += SPLIT_MAX) {
        size_t n = others - done < SPLIT_MAX ? others - done : SPLIT_MAX;
        for (size_t k = 0; k < n; k++) {
            refs[k] = other[done + k].ref;
            values[k] = other[done + k].value;
        }
        fmi2Status part = given ? inner.SetReal(c->inner, refs, n, values)
                                : inner.GetReal(c->inner, refs, n, values);
        if (!given)
            for (size_t k = 0; k < n; k++) value[other[done + k].position] = values[k];
        if (part > status) status = part;
    }
    if (other != local) free(other);
    return status;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                              fmi2Real value[]) {
    Instance *instance = c;
    if (!instance->direct) return inner.GetReal(instance->inner, vr, nvr, value);
    for (size_t i = 0; i < nvr; i++) {
        const fmi2Real *s = slot(instance, vr[i], 0);
        if (!s) return split(instance, vr, nvr, value, NULL);
        value[i] = *s;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                              const fmi2Real value[]) {
    Instance *instance = c;
    if (!instance->direct) return inner.SetReal(instance->inner, vr, nvr, value);
    for (size_t i = 0; i < nvr; i++)
        if (!slot(instance, vr[i], 1)) return split(instance, vr, nvr, NULL, value);
    for (size_t i = 0; i < nvr; i++) *slot(instance, vr[i], 1) = value[i];
    return fmi2OK;
}

/* The rest: pythonfmu's, with its own instance. */
#define INNER(c) (((Instance *)(c))->inner)

EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n,
                                      const fmi2String categories[]) {
    return inner.SetDebugLogging(INNER(c), on, n, categories);
}
EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolerance_defined,
                                      fmi2Real tolerance, fmi2Real start,
                                      fmi2Boolean stop_defined, fmi2Real stop) {
    return inner.SetupExperiment(INNER(c), tolerance_defined, tolerance, start, stop_defined,
                                 stop);
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    return inner.EnterInitializationMode(INNER(c));
}
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { return inner.Terminate(INNER(c)); }
/* Out of Initialization Mode, the slave's do_step is called here, as pythonfmu calls it (the
 * GIL taken, the two times as floats, true means fmi2OK and false fmi2Discard); pythonfmu then
 * hands the slave's log messages to the host, which a get of no value makes it do here. */
EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real time, fmi2Real step,
                             fmi2Boolean discard_previous) {
    Instance *instance = c;
    if (!instance->direct || !instance->step)
        return inner.DoStep(instance->inner, time, step, discard_previous);
    int gil = py.GILState_Ensure();
    PyObject *arguments[2] = {py.Float_FromDouble(time), py.Float_FromDouble(step)};
    PyObject *result = arguments[0] && arguments[1]
                           ? py.Vectorcall(instance->step, arguments, 2, NULL) : NULL;
    int ok = result ? py.Object_IsTrue(result) : -1;
    for (int k = 0; k < 2; k++)
        if (arguments[k]) py.DecRef(arguments[k]);
    if (result) py.DecRef(result);
    if (ok < 0) py.Err_Print(); /* the slaves catch every Exception: only a BaseException */
    long pending = py.List_Size(instance->log_queue);
    py.GILState_Release(gil);
    if (pending > 0) inner.GetReal(instance->inner, NULL, 0, NULL);
    if (ok == 1) {
        instance->last_time = time + step;
        return fmi2OK;
    }
    instance->last_time = time;
    instance->terminated = fmi2True;
    return ok == 0 ? fmi2Discard : fmi2Error;
}

EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    Instance *instance = c;
    if (instance->direct && instance->step && s == fmi2LastSuccessfulTime) { /* steps here */
        *value = instance->last_time;
        return fmi2OK;
    }
    return inner.GetRealStatus(instance->inner, s, value);
}

EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s,
                                       fmi2Boolean *value) {
    Instance *instance = c;
    if (instance->direct && instance->step && s == fmi2Terminated) {
        *value = instance->terminated;
        return fmi2OK;
    }
    return inner.GetBooleanStatus(instance->inner, s, value);
}
EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { return inner.CancelStep(INNER(c)); }

#define PASS_VALUES(name, type)                                                                \
    EXPORT fmi2Status fmi2##name(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,   \
                                 type value[]) {                                               \
        return inner.name(INNER(c), vr, nvr, value);                                           \
    }
PASS_VALUES(GetInteger, fmi2Integer)
PASS_VALUES(GetBoolean, fmi2Boolean)
PASS_VALUES(GetString, fmi2String)
PASS_VALUES(SetInteger, const fmi2Integer)
PASS_VALUES(SetBoolean, const fmi2Boolean)
PASS_VALUES(SetString, const fmi2String)

#define PASS_STATUS(name, type)                                                                \
    EXPORT fmi2Status fmi2##name(fmi2Component c, const fmi2StatusKind s, type *value) {       \
        return inner.name(INNER(c), s, value);                                                 \
    }
PASS_STATUS(GetStatus, fmi2Status)
PASS_STATUS(GetIntegerStatus, fmi2Integer)
PASS_STATUS(GetStringStatus, fmi2String)

EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    return inner.GetFMUstate(INNER(c), state);
}
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    return inner.SetFMUstate(INNER(c), state);
}
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    return inner.FreeFMUstate(INNER(c), state);
}
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
    return inner.SerializedFMUstateSize(INNER(c), state, size);
}
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[],
                                        size_t size) {
    return inner.SerializeFMUstate(INNER(c), state, bytes, size);
}
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size,
                                          fmi2FMUstate *state) {
    return inner.DeSerializeFMUstate(INNER(c), bytes, size, state);
}
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference unknowns[],
                                               size_t n_unknowns,
                                               const fmi2ValueReference knowns[], size_t n_knowns,
                                               const fmi2Real seed[], fmi2Real sensitivity[]) {
    return inner.GetDirectionalDerivative(INNER(c), unknowns, n_unknowns, knowns, n_knowns, seed,
                                          sensitivity);
}
EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                              size_t nvr, const fmi2Integer order[],
                                              const fmi2Real value[]) {
    return inner.SetRealInputDerivatives(INNER(c), vr, nvr, order, value);
}
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                               size_t nvr, const fmi2Integer order[],
                                               fmi2Real value[]) {
    return inner.GetRealOutputDerivatives(INNER(c), vr, nvr, order, value);
}

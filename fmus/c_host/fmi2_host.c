/* fmi2_host: a minimal FMI 2.0 co-simulation host in C99, as a third-party C tool would be.
 *
 *   fmi2_host <unzipped-fmu-dir> <stop-time> <step> [name=value | #vr=value ...] [--out results.csv]
 *             [--exit-normally]
 *
 * It reads the model identifier, the GUID and the scalar variables from the FMU's
 * modelDescription.xml, dlopens binaries/linux64/<modelIdentifier>.so, instantiates one slave
 * (logging on, resources as a file:// URI), sets the given parameters and inputs (by name, or by
 * value reference as #vr; held constant over the run), initializes at t = 0, steps with the fixed
 * communication step <step> (s) until <stop-time> (s), and writes one CSV row per communication
 * point: "time" then every Real, Integer and Boolean output in model-description order, Reals
 * printed with %.17g (exact round trip). The CSV goes to --out, else to stdout.
 *
 * Every FMI call's status is checked: anything but fmi2OK/fmi2Warning ends the run with one
 * line "fmi2_host: <call> failed ..." on stderr and exit status 1 (2 for bad command lines or
 * model descriptions). The FMU's log messages go to stderr, one line each.
 *
 * The process leaves with _exit() after flushing its output, skipping the exit handlers: a
 * pythonfmu FMU finalizes its embedded interpreter in one of them, and that (or a library
 * destructor after it) crashes on a corrupted heap in most runs. --exit-normally returns from
 * main instead, to show it.
 *
 * It knows nothing about Python: a pythonfmu FMU's binary does not link libpython, so the
 * process must already hold libpython's symbols globally when the FMU is loaded (LD_PRELOAD);
 * docs/interop_chost.md measures what is needed and why.
 *
 * Limits of the model-description scan (a string search, not an XML parser): attributes must be
 * double-quoted; comments and CDATA are not recognised; only the predefined entities
 * (&lt; &gt; &amp; &quot; &apos;) are decoded; String outputs are not recorded; the stop time
 * must be a whole number of steps. FMI types come from the Modelica Association's
 * fmi2FunctionTypes.h (2-clause BSD), included from fmpy's copy at build time.
 */
#define _XOPEN_SOURCE 700 /* realpath */

#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fmi2FunctionTypes.h"

#define MAX_VARIABLES 4096
#define MAX_SETTINGS 256

typedef enum { T_REAL, T_INTEGER, T_BOOLEAN, T_STRING } VarType;

typedef struct {
    char *name;
    char *causality;
    fmi2ValueReference vr;
    VarType type;
} Variable;

typedef struct {
    const Variable *variable;
    const char *text; /* the value as given on the command line */
    fmi2Real real;
    fmi2Integer integer;
    fmi2Boolean boolean;
} Setting;

/* The FMI functions the host calls, resolved from the FMU's shared library. */
typedef struct {
    fmi2InstantiateTYPE *Instantiate;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2SetRealTYPE *SetReal;
    fmi2SetIntegerTYPE *SetInteger;
    fmi2SetBooleanTYPE *SetBoolean;
    fmi2SetStringTYPE *SetString;
    fmi2GetRealTYPE *GetReal;
    fmi2GetIntegerTYPE *GetInteger;
    fmi2GetBooleanTYPE *GetBoolean;
    fmi2DoStepTYPE *DoStep;
    fmi2TerminateTYPE *Terminate;
    fmi2FreeInstanceTYPE *FreeInstance;
} Fmi2;

static int exit_normally = 0; /* --exit-normally: run the exit handlers (libraries' destructors) */

/* Flushes every output stream and ends the process, by default without the exit handlers. */
static void leave(int status) {
    fflush(NULL);
    if (exit_normally) exit(status);
    _exit(status);
}

static void die(int status, const char *format, ...) {
    va_list args;
    va_start(args, format);
    fputs("fmi2_host: ", stderr);
    vfprintf(stderr, format, args);
    fputc('\n', stderr);
    va_end(args);
    leave(status);
}

static const char *status_name(fmi2Status status) {
    static const char *names[] = {"fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal",
                                  "fmi2Pending"};
    return (unsigned)status < sizeof names / sizeof names[0] ? names[status] : "unknown status";
}

/* Ends the run unless the status is fmi2OK or fmi2Warning; `call` names the FMI function. */
static void check(fmi2Status status, const char *call, double time) {
    if (status != fmi2OK && status != fmi2Warning)
        die(1, "%s failed at t = %.17g s (%s)", call, time, status_name(status));
}

/* The FMU's messages, one line on stderr each. The message is printed as text, not used as a
 * printf format (as fmpy does): pythonfmu does not escape '%' in the messages it passes. */
static void logger(fmi2ComponentEnvironment environment, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)environment;
    fprintf(stderr, "[%s] %s %s: %s\n", instance ? instance : "?", status_name(status),
            category ? category : "", message ? message : "");
}

static char *read_file(const char *path) {
    FILE *file = fopen(path, "rb");
    if (!file) die(2, "cannot read %s: %s", path, strerror(errno));
    if (fseek(file, 0, SEEK_END) != 0) die(2, "cannot read %s: %s", path, strerror(errno));
    long size = ftell(file);
    rewind(file);
    char *text = malloc((size_t)size + 1);
    if (!text || fread(text, 1, (size_t)size, file) != (size_t)size) die(2, "cannot read %s", path);
    text[size] = '\0';
    fclose(file);
    return text;
}

/* The value of attribute `name` in the start tag [tag, end), entities decoded; NULL if absent. */
static char *attribute(const char *tag, const char *end, const char *name) {
    size_t length = strlen(name);
    for (const char *p = tag; p + length + 2 < end; p++) {
        if ((p[0] == ' ' || p[0] == '\t' || p[0] == '\n' || p[0] == '\r') &&
            strncmp(p + 1, name, length) == 0 && p[1 + length] == '=' && p[2 + length] == '"') {
            const char *value = p + length + 3;
            const char *close = memchr(value, '"', (size_t)(end - value));
            if (!close) return NULL;
            char *out = malloc((size_t)(close - value) + 1), *o = out;
            static const char *entities[][2] = {{"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"},
                                                {"&quot;", "\""}, {"&apos;", "'"}};
            for (const char *v = value; v < close;) {
                int decoded = 0;
                for (size_t e = 0; e < 5 && !decoded; e++) {
                    size_t n = strlen(entities[e][0]);
                    if ((size_t)(close - v) >= n && strncmp(v, entities[e][0], n) == 0) {
                        *o++ = entities[e][1][0];
                        v += n;
                        decoded = 1;
                    }
                }
                if (!decoded) *o++ = *v++;
            }
            *o = '\0';
            return out;
        }
    }
    return NULL;
}

/* The start tag beginning with `<element` (followed by a blank, '/' or '>') at or after `from`;
 * sets *end to its closing '>'. */
static const char *find_tag(const char *from, const char *element, const char **end) {
    size_t length = strlen(element);
    for (const char *p = strstr(from, element); p; p = strstr(p + 1, element)) {
        char next = p[length];
        if (p > from && p[-1] == '<' &&
            (next == ' ' || next == '\t' || next == '\n' || next == '\r' || next == '/' || next == '>')) {
            *end = strchr(p, '>');
            if (*end) return p - 1;
        }
    }
    return NULL;
}

typedef struct {
    char *model_identifier;
    char *guid;
    Variable variables[MAX_VARIABLES];
    size_t count;
} Model;

static void read_model(const char *xml_path, Model *model) {
    char *xml = read_file(xml_path);
    const char *end;
    const char *tag = find_tag(xml, "fmiModelDescription", &end);
    if (!tag || !(model->guid = attribute(tag, end, "guid")))
        die(2, "no fmiModelDescription guid in %s", xml_path);
    tag = find_tag(xml, "CoSimulation", &end);
    if (!tag || !(model->model_identifier = attribute(tag, end, "modelIdentifier")))
        die(2, "no CoSimulation modelIdentifier in %s (not a co-simulation FMU?)", xml_path);
    model->count = 0;
    for (tag = find_tag(xml, "ScalarVariable", &end); tag; tag = find_tag(end, "ScalarVariable", &end)) {
        if (model->count == MAX_VARIABLES) die(2, "more than %d variables in %s", MAX_VARIABLES, xml_path);
        Variable *v = &model->variables[model->count];
        char *vr = attribute(tag, end, "valueReference");
        v->name = attribute(tag, end, "name");
        v->causality = attribute(tag, end, "causality");
        if (!v->causality) v->causality = "local";
        if (!v->name || !vr) die(2, "ScalarVariable without name or valueReference in %s", xml_path);
        char *stop;
        unsigned long number = strtoul(vr, &stop, 10);
        if (*vr == '\0' || *stop != '\0' || number > UINT_MAX)
            die(2, "bad valueReference \"%s\" of %s in %s", vr, v->name, xml_path);
        v->vr = (fmi2ValueReference)number;
        free(vr);
        const char *type = end + 1;
        while (*type == ' ' || *type == '\t' || *type == '\n' || *type == '\r') type++;
        if (strncmp(type, "<Real", 5) == 0) v->type = T_REAL;
        else if (strncmp(type, "<Integer", 8) == 0 || strncmp(type, "<Enumeration", 12) == 0)
            v->type = T_INTEGER;
        else if (strncmp(type, "<Boolean", 8) == 0) v->type = T_BOOLEAN;
        else if (strncmp(type, "<String", 7) == 0) v->type = T_STRING;
        else die(2, "no type element after ScalarVariable %s in %s", v->name, xml_path);
        model->count++;
    }
    free(xml);
}

/* The variable named `key`, or with value reference N for "#N" (ambiguous across types: error). */
static const Variable *lookup(const Model *model, const char *key, const char *xml_path) {
    const Variable *found = NULL;
    if (key[0] == '#') {
        char *stop;
        unsigned long vr = strtoul(key + 1, &stop, 10);
        if (key[1] == '\0' || *stop != '\0') die(2, "bad value reference \"%s\" (want #N)", key);
        for (size_t i = 0; i < model->count; i++) {
            if (model->variables[i].vr != vr) continue;
            if (found && found->type != model->variables[i].type)
                die(2, "value reference %s is ambiguous in %s (several types)", key, xml_path);
            found = &model->variables[i];
        }
    } else {
        for (size_t i = 0; i < model->count && !found; i++)
            if (strcmp(model->variables[i].name, key) == 0) found = &model->variables[i];
    }
    if (!found) die(2, "no variable \"%s\" in %s", key, xml_path);
    return found;
}

static Setting parse_setting(const Model *model, char *argument, const char *xml_path) {
    char *equals = strchr(argument, '=');
    if (!equals || equals == argument) die(2, "bad argument \"%s\" (want name=value or #vr=value)", argument);
    *equals = '\0';
    Setting s = {lookup(model, argument, xml_path), equals + 1, 0.0, 0, fmi2False};
    const char *causality = s.variable->causality;
    if (strcmp(causality, "parameter") != 0 && strcmp(causality, "input") != 0)
        die(2, "variable \"%s\" is not a parameter or input (causality %s)", s.variable->name, causality);
    char *stop;
    errno = 0;
    switch (s.variable->type) {
    case T_REAL:
        s.real = strtod(s.text, &stop);
        if (*s.text == '\0' || *stop != '\0' || errno)
            die(2, "bad Real value \"%s\" for %s", s.text, s.variable->name);
        break;
    case T_INTEGER: {
        long value = strtol(s.text, &stop, 10);
        if (*s.text == '\0' || *stop != '\0' || errno || value < INT_MIN || value > INT_MAX)
            die(2, "bad Integer value \"%s\" for %s", s.text, s.variable->name);
        s.integer = (fmi2Integer)value;
        break;
    }
    case T_BOOLEAN:
        if (strcmp(s.text, "true") == 0 || strcmp(s.text, "1") == 0) s.boolean = fmi2True;
        else if (strcmp(s.text, "false") == 0 || strcmp(s.text, "0") == 0) s.boolean = fmi2False;
        else die(2, "bad Boolean value \"%s\" for %s (want true, false, 1 or 0)", s.text, s.variable->name);
        break;
    case T_STRING:
        break;
    }
    return s;
}

static void apply_setting(const Fmi2 *fmi, fmi2Component c, const Setting *s) {
    const fmi2ValueReference *vr = &s->variable->vr;
    fmi2Status status = fmi2OK;
    const char *call = "";
    switch (s->variable->type) {
    case T_REAL: status = fmi->SetReal(c, vr, 1, &s->real); call = "fmi2SetReal"; break;
    case T_INTEGER: status = fmi->SetInteger(c, vr, 1, &s->integer); call = "fmi2SetInteger"; break;
    case T_BOOLEAN: status = fmi->SetBoolean(c, vr, 1, &s->boolean); call = "fmi2SetBoolean"; break;
    case T_STRING: status = fmi->SetString(c, vr, 1, &s->text); call = "fmi2SetString"; break;
    }
    if (status != fmi2OK && status != fmi2Warning)
        die(1, "%s failed for %s=%s (%s)", call, s->variable->name, s->text, status_name(status));
}

static void *resolve(void *library, const char *symbol, const char *path) {
    void *function = dlsym(library, symbol);
    if (!function) die(1, "dlsym %s failed in %s: %s", symbol, path, dlerror());
    return function;
}

/* POSIX's way of storing dlsym's object pointer into a function pointer. */
#define RESOLVE(field, symbol) (*(void **)(&fmi.field) = resolve(library, symbol, library_path))

/* "file://" + the absolute path, every byte but [A-Za-z0-9/._~-] percent-encoded (as Python's
 * pathlib.Path.as_uri, which fmpy uses). */
static char *file_uri(const char *absolute_path) {
    char *uri = malloc(7 + 3 * strlen(absolute_path) + 1), *o = uri + 7;
    memcpy(uri, "file://", 7);
    for (const unsigned char *p = (const unsigned char *)absolute_path; *p; p++) {
        if ((*p >= 'A' && *p <= 'Z') || (*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9') ||
            strchr("/._~-", *p))
            *o++ = (char)*p;
        else
            o += sprintf(o, "%%%02X", *p);
    }
    *o = '\0';
    return uri;
}

/* The recorded outputs: every Real, Integer and Boolean output, fetched with one fmi2Get<Type>
 * call per type and step (as a tool does), printed in model-description order. */
typedef struct {
    const Variable *variables[MAX_VARIABLES];
    size_t count;
    fmi2ValueReference vrs[3][MAX_VARIABLES]; /* per type T_REAL, T_INTEGER, T_BOOLEAN */
    size_t n[3];
} Outputs;

static void collect_outputs(const Model *model, Outputs *o) {
    memset(o, 0, sizeof *o);
    for (size_t i = 0; i < model->count; i++) {
        const Variable *v = &model->variables[i];
        if (strcmp(v->causality, "output") != 0 || v->type == T_STRING) continue;
        o->variables[o->count++] = v;
        o->vrs[v->type][o->n[v->type]++] = v->vr;
    }
}

static void write_row(FILE *out, double time, const Fmi2 *fmi, fmi2Component c, const Outputs *o) {
    static fmi2Real reals[MAX_VARIABLES];
    static fmi2Integer integers[MAX_VARIABLES];
    static fmi2Boolean booleans[MAX_VARIABLES];
    if (o->n[T_REAL]) check(fmi->GetReal(c, o->vrs[T_REAL], o->n[T_REAL], reals), "fmi2GetReal", time);
    if (o->n[T_INTEGER])
        check(fmi->GetInteger(c, o->vrs[T_INTEGER], o->n[T_INTEGER], integers), "fmi2GetInteger", time);
    if (o->n[T_BOOLEAN])
        check(fmi->GetBoolean(c, o->vrs[T_BOOLEAN], o->n[T_BOOLEAN], booleans), "fmi2GetBoolean", time);
    size_t next[3] = {0, 0, 0};
    fprintf(out, "%.17g", time);
    for (size_t k = 0; k < o->count; k++) {
        VarType type = o->variables[k]->type;
        size_t j = next[type]++;
        if (type == T_REAL) fprintf(out, ",%.17g", reals[j]);
        else if (type == T_INTEGER) fprintf(out, ",%d", integers[j]);
        else fprintf(out, ",%d", booleans[j] ? 1 : 0);
    }
    fputc('\n', out);
}

static double parse_time(const char *text, const char *what) {
    char *stop;
    double value = strtod(text, &stop);
    if (*text == '\0' || *stop != '\0' || !isfinite(value) || value <= 0.0)
        die(2, "bad %s \"%s\" (want a positive number of seconds)", what, text);
    return value;
}

int main(int argc, char **argv) {
    if (argc < 4)
        die(2, "usage: fmi2_host <unzipped-fmu-dir> <stop-time> <step> [name=value | #vr=value ...] "
               "[--out results.csv] [--exit-normally]");
    char directory[PATH_MAX];
    if (!realpath(argv[1], directory)) die(2, "no FMU folder %s: %s", argv[1], strerror(errno));
    double stop_time = parse_time(argv[2], "stop time");
    double step = parse_time(argv[3], "step");
    double steps_real = round(stop_time / step);
    if (fabs(steps_real * step - stop_time) > 1e-9 * stop_time || steps_real > 1e9)
        die(2, "stop time %s is not a whole number of steps %s", argv[2], argv[3]);
    long steps = (long)steps_real;

    char xml_path[PATH_MAX + 32], library_path[PATH_MAX + 512], resources[PATH_MAX + 16];
    snprintf(xml_path, sizeof xml_path, "%s/modelDescription.xml", directory);
    static Model model;
    read_model(xml_path, &model);

    static Setting settings[MAX_SETTINGS];
    size_t n_settings = 0;
    const char *out_path = NULL;
    for (int i = 4; i < argc; i++) {
        if (strcmp(argv[i], "--out") == 0) {
            if (++i == argc) die(2, "--out needs a file name");
            out_path = argv[i];
        } else if (strcmp(argv[i], "--exit-normally") == 0) {
            exit_normally = 1;
        } else {
            if (n_settings == MAX_SETTINGS) die(2, "more than %d settings", MAX_SETTINGS);
            settings[n_settings++] = parse_setting(&model, argv[i], xml_path);
        }
    }
    static Outputs outputs;
    collect_outputs(&model, &outputs);

    /* RTLD_NOW: an unresolvable symbol (libpython's, for a pythonfmu FMU) fails here, not later. */
    snprintf(library_path, sizeof library_path, "%s/binaries/linux64/%s.so", directory, model.model_identifier);
    void *library = dlopen(library_path, RTLD_NOW | RTLD_LOCAL);
    if (!library) die(1, "dlopen failed: %s", dlerror());
    Fmi2 fmi;
    RESOLVE(Instantiate, "fmi2Instantiate");
    RESOLVE(SetupExperiment, "fmi2SetupExperiment");
    RESOLVE(EnterInitializationMode, "fmi2EnterInitializationMode");
    RESOLVE(ExitInitializationMode, "fmi2ExitInitializationMode");
    RESOLVE(SetReal, "fmi2SetReal");
    RESOLVE(SetInteger, "fmi2SetInteger");
    RESOLVE(SetBoolean, "fmi2SetBoolean");
    RESOLVE(SetString, "fmi2SetString");
    RESOLVE(GetReal, "fmi2GetReal");
    RESOLVE(GetInteger, "fmi2GetInteger");
    RESOLVE(GetBoolean, "fmi2GetBoolean");
    RESOLVE(DoStep, "fmi2DoStep");
    RESOLVE(Terminate, "fmi2Terminate");
    RESOLVE(FreeInstance, "fmi2FreeInstance");

    FILE *out = stdout;
    if (out_path && !(out = fopen(out_path, "w"))) die(2, "cannot write %s: %s", out_path, strerror(errno));

    snprintf(resources, sizeof resources, "%s/resources", directory);
    char *resource_uri = file_uri(resources);
    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi.Instantiate(model.model_identifier, fmi2CoSimulation, model.guid, resource_uri,
                                      &callbacks, fmi2False, fmi2True);
    if (!c) die(1, "fmi2Instantiate failed for %s (returned NULL)", library_path);

    /* fmpy's order: setup, set values, enter and exit initialization mode. */
    check(fmi.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, stop_time), "fmi2SetupExperiment", 0.0);
    for (size_t i = 0; i < n_settings; i++) apply_setting(&fmi, c, &settings[i]);
    check(fmi.EnterInitializationMode(c), "fmi2EnterInitializationMode", 0.0);
    check(fmi.ExitInitializationMode(c), "fmi2ExitInitializationMode", 0.0);

    fputs("time", out);
    for (size_t k = 0; k < outputs.count; k++) fprintf(out, ",%s", outputs.variables[k]->name);
    fputc('\n', out);
    write_row(out, 0.0, &fmi, c, &outputs);
    for (long k = 0; k < steps; k++) {
        double time = (double)k * step, next = (double)(k + 1) * step;
        check(fmi.DoStep(c, time, next - time, fmi2True), "fmi2DoStep", time);
        write_row(out, next, &fmi, c, &outputs);
    }
    check(fmi.Terminate(c), "fmi2Terminate", stop_time);
    fmi.FreeInstance(c);
    if (fflush(out) != 0 || (out != stdout && fclose(out) != 0)) die(2, "cannot write %s", out_path);
    leave(0);
}

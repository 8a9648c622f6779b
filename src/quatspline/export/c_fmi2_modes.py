"""The FMI 2.0 functions of the two interfaces, model exchange and co-simulation.

Part of the C text of :mod:`quatspline.export.c_fmi2` (which uses the instance struct,
the state masks and the helpers it defines): no continuous states and no event
indicators for model exchange; for co-simulation a step only advances the time, the
outputs being functions of the inputs alone.
"""

from __future__ import annotations

__all__ = ["MODES"]

MODES = r"""
/* ---------------------------------------------------------------- model exchange */

fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    Instance *comp = (Instance *)c;
    if (bad_state(comp, "fmi2EnterEventMode", EventMode | ContinuousTimeMode))
        return fmi2Error;
    comp->state = EventMode;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *eventInfo)
{
    Instance *comp = (Instance *)c;
    if (bad_state(comp, "fmi2NewDiscreteStates", EventMode))
        return fmi2Error;
    if (!eventInfo) {
        log_error(comp, "fmi2NewDiscreteStates", "null eventInfo");
        return fmi2Error;
    }
    eventInfo->newDiscreteStatesNeeded = fmi2False;
    eventInfo->terminateSimulation = fmi2False;
    eventInfo->nominalsOfContinuousStatesChanged = fmi2False;
    eventInfo->valuesOfContinuousStatesChanged = fmi2False;
    eventInfo->nextEventTimeDefined = fmi2False;
    eventInfo->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    Instance *comp = (Instance *)c;
    if (bad_state(comp, "fmi2EnterContinuousTimeMode", EventMode))
        return fmi2Error;
    comp->state = ContinuousTimeMode;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
                                       fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation)
{
    Instance *comp = (Instance *)c;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (bad_state(comp, "fmi2CompletedIntegratorStep", ContinuousTimeMode))
        return fmi2Error;
    if (enterEventMode)
        *enterEventMode = fmi2False;
    if (terminateSimulation)
        *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    Instance *comp = (Instance *)c;
    if (bad_state(comp, "fmi2SetTime", EventMode | ContinuousTimeMode))
        return fmi2Error;
    comp->time = time;
    return fmi2OK;
}

/* No continuous states and no event indicators: only empty arrays are accepted. */
#define NO_STATES(function, type, states)                                 \
    fmi2Status function(fmi2Component c, type array, size_t n)            \
    {                                                                     \
        Instance *comp = (Instance *)c;                                   \
        (void)array;                                                      \
        if (bad_state(comp, #function, states))                           \
            return fmi2Error;                                             \
        if (n != 0) {                                                     \
            log_error(comp, #function, "the FMU has no continuous states" \
                                       " or event indicators");           \
            return fmi2Error;                                             \
        }                                                                 \
        return fmi2OK;                                                    \
    }

NO_STATES(fmi2SetContinuousStates, const fmi2Real *, ContinuousTimeMode)
NO_STATES(fmi2GetDerivatives, fmi2Real *, InitializationMode | RUNNING | Terminated)
NO_STATES(fmi2GetEventIndicators, fmi2Real *, InitializationMode | RUNNING | Terminated)
NO_STATES(fmi2GetContinuousStates, fmi2Real *, InitializationMode | RUNNING | Terminated)
NO_STATES(fmi2GetNominalsOfContinuousStates, fmi2Real *, ANY_STATE)

/* ---------------------------------------------------------------- co-simulation */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    return unsupported(c, "fmi2SetRealInputDerivatives");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[], fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    return unsupported(c, "fmi2GetRealOutputDerivatives");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    Instance *comp = (Instance *)c;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (bad_state(comp, "fmi2DoStep", StepComplete))
        return fmi2Error;
    if (!(communicationStepSize >= 0.0)) {
        log_error(comp, "fmi2DoStep", "negative or NaN communication step size");
        return fmi2Error;
    }
    comp->time = currentCommunicationPoint + communicationStepSize;
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) { return unsupported(c, "fmi2CancelStep"); }

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    (void)s;
    (void)value;
    return bad_state((Instance *)c, "fmi2GetStatus", StepComplete) ? fmi2Error : fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    Instance *comp = (Instance *)c;
    if (bad_state(comp, "fmi2GetRealStatus", StepComplete))
        return fmi2Error;
    if (s != fmi2LastSuccessfulTime || !value)
        return fmi2Discard;
    *value = comp->time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)s;
    (void)value;
    return bad_state((Instance *)c, "fmi2GetIntegerStatus", StepComplete) ? fmi2Error
                                                                          : fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    Instance *comp = (Instance *)c;
    if (bad_state(comp, "fmi2GetBooleanStatus", StepComplete))
        return fmi2Error;
    if (s != fmi2Terminated || !value)
        return fmi2Discard;
    *value = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)s;
    (void)value;
    return bad_state((Instance *)c, "fmi2GetStringStatus", StepComplete) ? fmi2Error
                                                                         : fmi2Discard;
}
"""

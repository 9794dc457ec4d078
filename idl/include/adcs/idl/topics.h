#pragma once
/// @file
/// The one header that pulls in every generated type, with the topic and QoS profile names
/// (adcs/idl/names.h).

#include "adcs/idl/attitudePubSubTypes.h"
#include "adcs/idl/body_ratePubSubTypes.h"
#include "adcs/idl/command_receiptPubSubTypes.h"
#include "adcs/idl/loop_timingPubSubTypes.h"
#include "adcs/idl/sensor_setPubSubTypes.h"
#include "adcs/idl/wheel_telemetryPubSubTypes.h"
#include "adcs/idl/wheel_torque_commandPubSubTypes.h"
#include "adcs/idl/names.h"

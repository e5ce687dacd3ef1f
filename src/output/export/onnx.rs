//! The ONNX export: the network as an ONNX graph (IR 8, opset 17, doubles) with inputs `inputs` [batch, 9] and `state` [batch, S] and outputs `outputs` [batch, 2] and `state_out` [batch, S], so a recurrent network's memory is explicit.

use super::params::{NetworkParams, RobotNotes, describe, io_notes};
use super::protobuf::Message;
use crate::model::ann::{NUM_INPUTS, NUM_OUTPUTS};
use crate::model::brain::NetworkKind;

/// ONNX's `TensorProto.DataType` for doubles.
const DOUBLE: i64 = 11;
/// The ONNX IR version written.
const IR_VERSION: i64 = 8;
/// The default domain's opset used.
const OPSET: i64 = 17;

struct Graph {
    nodes: Vec<Message>,
    initializers: Vec<Message>,
    count: usize,
}

impl Graph {
    fn constant(&mut self, name: &str, dims: &[usize], values: &[f64]) -> String {
        debug_assert_eq!(dims.iter().product::<usize>(), values.len());
        let mut t = Message::new();
        for &d in dims {
            t.int(1, d as i64);
        }
        t.int(2, DOUBLE).string(8, name);
        let raw: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        t.bytes(9, &raw);
        self.initializers.push(t);
        name.to_owned()
    }

    fn node(&mut self, op: &str, inputs: &[&str], output: Option<&str>) -> String {
        self.count += 1;
        let out = output.map_or_else(|| format!("t{}", self.count), str::to_owned);
        let mut n = Message::new();
        for i in inputs {
            n.string(1, i);
        }
        n.string(2, &out)
            .string(3, &format!("{op}_{}", self.count))
            .string(4, op);
        self.nodes.push(n);
        out
    }
}

fn value_info(name: &str, width: usize, doc: &str) -> Message {
    let mut batch = Message::new();
    batch.string(2, "batch");
    let mut w = Message::new();
    w.int(1, width as i64);
    let mut shape = Message::new();
    shape.message(1, &batch).message(1, &w);
    let mut tensor = Message::new();
    tensor.int(1, DOUBLE).message(2, &shape);
    let mut ty = Message::new();
    ty.message(1, &tensor);
    let mut v = Message::new();
    v.string(1, name).message(2, &ty).string(3, doc);
    v
}

/// The ONNX model of `params`, named `name`; `about` says which controller.
pub fn onnx_model(params: &NetworkParams, name: &str, about: &str, notes: &RobotNotes) -> Vec<u8> {
    let mut g = Graph {
        nodes: Vec::new(),
        initializers: Vec::new(),
        count: 0,
    };
    // A network with no hidden neuron gets one of zero weights (its output σ(0) reaches
    // nothing), since ONNX runtimes handle empty dimensions unevenly.
    let k = params.hidden.len().max(1);
    let neuron = |n: usize| params.hidden.get(n);
    let w_in_t: Vec<f64> = (0..NUM_INPUTS)
        .flat_map(|j| (0..k).map(move |n| neuron(n).map_or(0.0, |h| h.w_in[j])))
        .collect();
    let b_h: Vec<f64> = (0..k).map(|n| neuron(n).map_or(0.0, |h| h.bias)).collect();
    let w_out_t: Vec<f64> = (0..k)
        .flat_map(|n| (0..NUM_OUTPUTS).map(move |o| params.w_out[o].get(n).copied().unwrap_or(0.0)))
        .collect();
    let w_in = g.constant("W_in_T", &[NUM_INPUTS, k], &w_in_t);
    let b_hidden = g.constant("b_hidden", &[k], &b_h);
    let w_out = g.constant("W_out_T", &[k, NUM_OUTPUTS], &w_out_t);
    let b_out = g.constant("b_out", &[NUM_OUTPUTS], &params.b_out);
    let x = g.node("MatMul", &["inputs", &w_in], None);
    let hidden = if params.is_recurrent() {
        let w_rec_t: Vec<f64> = (0..k)
            .flat_map(|from| {
                (0..k).map(move |to| {
                    neuron(to)
                        .and_then(|h| h.w_recurrent.get(from))
                        .copied()
                        .unwrap_or(0.0)
                })
            })
            .collect();
        let w_rec = g.constant("W_rec_T", &[k, k], &w_rec_t);
        let r = g.node("MatMul", &["state", &w_rec], None);
        let sum = g.node("Add", &[&x, &r], None);
        let pre = g.node("Add", &[&sum, &b_hidden], None);
        let target = g.node("Sigmoid", &[&pre], None);
        let next = if params.kind == NetworkKind::Ctrnn {
            let rates: Vec<f64> = (0..k).map(|n| neuron(n).map_or(1.0, |h| h.rate)).collect();
            let rate = g.constant("rate", &[k], &rates);
            let d = g.node("Sub", &[&target, "state"], None);
            let step = g.node("Mul", &[&rate, &d], None);
            g.node("Add", &["state", &step], None)
        } else {
            target
        };
        g.node("Identity", &[&next], Some("state_out"))
    } else {
        g.node("Identity", &["state"], Some("state_out"));
        let pre = g.node("Add", &[&x, &b_hidden], None);
        g.node("Sigmoid", &[&pre], None)
    };
    let mut y = g.node("MatMul", &[&hidden, &w_out], None);
    if let Some(d) = &params.w_direct {
        let d_t: Vec<f64> = (0..NUM_INPUTS)
            .flat_map(|j| (0..NUM_OUTPUTS).map(move |o| d[o][j]))
            .collect();
        let w_d = g.constant("W_direct_T", &[NUM_INPUTS, NUM_OUTPUTS], &d_t);
        let direct = g.node("MatMul", &["inputs", &w_d], None);
        y = g.node("Add", &[&y, &direct], None);
    }
    let pre_out = g.node("Add", &[&y, &b_out], None);
    g.node("Sigmoid", &[&pre_out], Some("outputs"));

    let mut doc = vec![format!("{name}: {about}; {}.", describe(params))];
    doc.extend(io_notes(notes));
    doc.push(format!(
        "state [batch, {}]: each kept hidden neuron's last output (zeros at an episode's start){}; feed state_out back as the next step's state.",
        params.state_size(),
        if params.is_recurrent() { "" } else { ", unused by a feed-forward network" }
    ));
    let mut graph = Message::new();
    for n in &g.nodes {
        graph.message(1, n);
    }
    graph.string(2, name);
    for t in &g.initializers {
        graph.message(5, t);
    }
    graph.string(10, &doc.join("\n"));
    graph
        .message(
            11,
            &value_info(
                "inputs",
                NUM_INPUTS,
                "8 IR sensors then the RF receiver, each in [0, 1]",
            ),
        )
        .message(
            11,
            &value_info("state", params.state_size(), "the recurrent state"),
        )
        .message(
            12,
            &value_info("outputs", NUM_OUTPUTS, "left and right wheel, in [0, 1]"),
        )
        .message(
            12,
            &value_info("state_out", params.state_size(), "the next state"),
        );
    let mut opset = Message::new();
    opset.string(1, "").int(2, OPSET);
    let mut model = Message::new();
    model
        .int(1, IR_VERSION)
        .string(2, "rf-homing")
        .string(3, env!("CARGO_PKG_VERSION"))
        .string(6, &doc.join("\n"))
        .message(7, &graph)
        .message(8, &opset);
    model.into_bytes()
}

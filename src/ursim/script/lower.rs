//! A parsed program lowered for the runtime: every call checked against the builtins'
//! signatures (names, parameters, defaults) before anything runs, and the statements of each
//! thread flattened to ops with jumps (a `while` is a test and a jump back, an `if` a test
//! and a jump over), each with its line.

use std::sync::Arc;

use super::ScriptError;
use super::ast::{Arg, Call, Expr, Stmt, StmtKind};
use super::snippet;

/// One lowered statement.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Op {
    Assign {
        global: bool,
        name: String,
        value: Expr,
    },
    Builtin(Builtin, Vec<Expr>),
    Run {
        handle: Option<String>,
        thread: usize,
    },
    Kill(String),
    JumpUnless {
        cond: Expr,
        to: usize,
    },
    Jump(usize),
    Halt,
}

/// The statements a program may call for their effect, with their parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Builtin {
    MoveJ,
    MoveL,
    StopL,
    StopJ,
    SetTcp,
    WriteOutputInt,
    Sync,
    Sleep,
    TextMsg,
}

/// A parameter's default.
#[derive(Clone, Copy)]
enum ParamDefault {
    Required,
    Number(f64),
    Empty,
}

/// Parameter names and defaults of a builtin statement.
fn statement_signature(name: &str) -> Option<(Builtin, &'static [(&'static str, ParamDefault)])> {
    use ParamDefault::{Empty, Number, Required};
    Some(match name {
        "movej" => (
            Builtin::MoveJ,
            &[("q", Required), ("a", Number(1.4)), ("v", Number(1.05))],
        ),
        "movel" => (
            Builtin::MoveL,
            &[("pose", Required), ("a", Number(1.2)), ("v", Number(0.25))],
        ),
        "stopl" => (Builtin::StopL, &[("a", Required)]),
        "stopj" => (Builtin::StopJ, &[("a", Required)]),
        "set_tcp" => (Builtin::SetTcp, &[("pose", Required)]),
        "write_output_integer_register" => (
            Builtin::WriteOutputInt,
            &[("address", Required), ("value", Required)],
        ),
        "sync" => (Builtin::Sync, &[]),
        "sleep" => (Builtin::Sleep, &[("t", Required)]),
        "textmsg" => (Builtin::TextMsg, &[("s1", Required), ("s2", Empty)]),
        _ => return None,
    })
}

/// Parameter names of a builtin function (an expression).
fn function_params(name: &str) -> Option<&'static [&'static str]> {
    Some(match name {
        "read_input_integer_register" => &["address"],
        "get_steptime" | "get_actual_tcp_pose" => &[],
        "pose_trans" => &["p_from", "p_from_to"],
        _ => return None,
    })
}

/// Positional then named arguments put in parameter order.
fn bind(line: usize, call: &Call, params: &[&str]) -> Result<Vec<Option<Expr>>, ScriptError> {
    let mut out: Vec<Option<Expr>> = vec![None; params.len()];
    let err = |m: String| ScriptError::new(line, 1, format!("{}: {m}", call.name));
    for (i, Arg { name, value }) in call.args.iter().enumerate() {
        let slot = match name {
            Some(n) => params
                .iter()
                .position(|p| p == n)
                .ok_or_else(|| err(format!("unknown parameter {}", snippet(n))))?,
            None if i < params.len() => i,
            None => return Err(err("too many arguments".into())),
        };
        if out[slot].is_some() {
            return Err(err(format!("{} given twice", params[slot])));
        }
        out[slot] = Some(value.clone());
    }
    Ok(out)
}

/// Checks every function call inside an expression.
fn check_expr(line: usize, e: &Expr) -> Result<(), ScriptError> {
    match e {
        Expr::Call(call) => {
            let Some(params) = function_params(&call.name) else {
                let message = if statement_signature(&call.name).is_some() {
                    format!("{} has no value", call.name)
                } else {
                    format!("unsupported function {}", snippet(&call.name))
                };
                return Err(ScriptError::new(line, 1, message));
            };
            let bound = bind(line, call, params)?;
            if bound.iter().any(Option::is_none) {
                return Err(ScriptError::new(
                    line,
                    1,
                    format!("{}: missing an argument", call.name),
                ));
            }
            call.args
                .iter()
                .try_for_each(|a| check_expr(line, &a.value))
        }
        Expr::List { items, .. } => items.iter().try_for_each(|i| check_expr(line, i)),
        Expr::Unary(_, inner) => check_expr(line, inner),
        Expr::Binary(_, a, b) => {
            check_expr(line, a)?;
            check_expr(line, b)
        }
        Expr::Number(_) | Expr::Bool(_) | Expr::Str(_) | Expr::Name(_) => Ok(()),
    }
}

/// The lowered code of one thread: ops with their lines.
pub(super) type Code = Arc<[(usize, Op)]>;

struct Lowering<'a> {
    threads: &'a [String],
    ops: Vec<(usize, Op)>,
}

impl Lowering<'_> {
    fn block(&mut self, body: &[Stmt]) -> Result<(), ScriptError> {
        for s in body {
            self.stmt(s)?;
        }
        Ok(())
    }

    fn stmt(&mut self, s: &Stmt) -> Result<(), ScriptError> {
        let line = s.line;
        match &s.kind {
            StmtKind::Assign {
                global,
                name,
                value,
            } => {
                check_expr(line, value)?;
                self.ops.push((
                    line,
                    Op::Assign {
                        global: *global,
                        name: name.clone(),
                        value: value.clone(),
                    },
                ));
            }
            StmtKind::Call(call) => {
                let Some((builtin, params)) = statement_signature(&call.name) else {
                    let message = if function_params(&call.name).is_some() {
                        format!("the value of {} is not used", call.name)
                    } else {
                        format!("unsupported function {}", snippet(&call.name))
                    };
                    return Err(ScriptError::new(line, 1, message));
                };
                let names: Vec<&str> = params.iter().map(|(n, _)| *n).collect();
                let bound = bind(line, call, &names)?;
                let mut args = Vec::with_capacity(params.len());
                for ((name, default), value) in params.iter().zip(bound) {
                    let value = match (value, default) {
                        (Some(v), _) => v,
                        (None, ParamDefault::Number(d)) => Expr::Number(*d),
                        (None, ParamDefault::Empty) => Expr::Str(String::new()),
                        (None, ParamDefault::Required) => {
                            return Err(ScriptError::new(
                                line,
                                1,
                                format!("{}: missing {name}", call.name),
                            ));
                        }
                    };
                    check_expr(line, &value)?;
                    args.push(value);
                }
                self.ops.push((line, Op::Builtin(builtin, args)));
            }
            StmtKind::Run { handle, thread } => {
                let index = self
                    .threads
                    .iter()
                    .position(|t| t == thread)
                    .ok_or_else(|| {
                        ScriptError::new(line, 1, format!("no thread {}", snippet(thread)))
                    })?;
                self.ops.push((
                    line,
                    Op::Run {
                        handle: handle.clone(),
                        thread: index,
                    },
                ));
            }
            StmtKind::Kill(handle) => self.ops.push((line, Op::Kill(handle.clone()))),
            StmtKind::Halt => self.ops.push((line, Op::Halt)),
            StmtKind::While { cond, body } => {
                check_expr(line, cond)?;
                let top = self.ops.len();
                self.ops.push((line, Op::Jump(0)));
                self.block(body)?;
                self.ops.push((line, Op::Jump(top)));
                let end = self.ops.len();
                self.ops[top] = (
                    line,
                    Op::JumpUnless {
                        cond: cond.clone(),
                        to: end,
                    },
                );
            }
            StmtKind::If {
                cond,
                then,
                otherwise,
            } => {
                check_expr(line, cond)?;
                let test = self.ops.len();
                self.ops.push((line, Op::Jump(0)));
                self.block(then)?;
                let skip = self.ops.len();
                self.ops.push((line, Op::Jump(0)));
                let else_at = self.ops.len();
                self.block(otherwise)?;
                let end = self.ops.len();
                self.ops[test] = (
                    line,
                    Op::JumpUnless {
                        cond: cond.clone(),
                        to: else_at,
                    },
                );
                self.ops[skip] = (line, Op::Jump(end));
            }
        }
        Ok(())
    }
}

pub(super) fn lower(body: &[Stmt], threads: &[String]) -> Result<Code, ScriptError> {
    let mut l = Lowering {
        threads,
        ops: Vec::new(),
    };
    l.block(body)?;
    Ok(l.ops.into())
}

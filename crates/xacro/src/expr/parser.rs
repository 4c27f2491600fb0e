//! Recursive-descent parser producing an [`Expr`] tree, following Python's
//! operator precedence.

use super::EvalError;
pub(crate) use super::ast::{BinOp, CmpOp, Expr, UnOp};
use super::lexer::{Tok, tokenize};

/// Maximum nesting depth of an expression (parentheses, unary operators, ...).
const MAX_DEPTH: usize = 100;

/// Parses a complete expression.
pub(crate) fn parse(src: &str) -> Result<Expr, EvalError> {
    let toks = tokenize(src)?;
    if toks.is_empty() {
        return Err(EvalError::Syntax("empty expression".into()));
    }
    let mut p = Parser {
        toks,
        pos: 0,
        depth: 0,
    };
    let e = p.tuple_or_expr()?;
    match p.peek() {
        None => Ok(e),
        Some(t) => Err(EvalError::Syntax(format!("unexpected {}", describe(t)))),
    }
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Name(n) => format!("name '{n}'"),
        Tok::Int(i) => format!("number {i}"),
        Tok::Float(f) => format!("number {f}"),
        Tok::Str(_) => "string".into(),
        Tok::Op(o) => format!("'{o}'"),
    }
}

struct Parser {
    toks: Vec<Tok>,
    pos: usize,
    depth: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos)
    }

    fn is_op(&self, op: &str) -> bool {
        matches!(self.peek(), Some(Tok::Op(o)) if *o == op)
    }

    fn is_kw(&self, kw: &str) -> bool {
        matches!(self.peek(), Some(Tok::Name(n)) if n == kw)
    }

    fn eat_op(&mut self, op: &str) -> bool {
        let hit = self.is_op(op);
        if hit {
            self.pos += 1;
        }
        hit
    }

    fn eat_kw(&mut self, kw: &str) -> bool {
        let hit = self.is_kw(kw);
        if hit {
            self.pos += 1;
        }
        hit
    }

    fn expect_op(&mut self, op: &str) -> Result<(), EvalError> {
        if self.eat_op(op) {
            Ok(())
        } else {
            Err(match self.peek() {
                Some(t) => EvalError::Syntax(format!("expected '{op}', found {}", describe(t))),
                None => EvalError::Syntax(format!("expected '{op}' at end of expression")),
            })
        }
    }

    fn enter(&mut self) -> Result<(), EvalError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            Err(EvalError::Syntax("expression nested too deeply".into()))
        } else {
            Ok(())
        }
    }

    /// `a, b, c` at the top level or inside parentheses yields a tuple.
    fn tuple_or_expr(&mut self) -> Result<Expr, EvalError> {
        let first = self.expr()?;
        if !self.is_op(",") {
            return Ok(first);
        }
        let mut items = vec![first];
        while self.eat_op(",") {
            if self.at_close() {
                break;
            }
            items.push(self.expr()?);
        }
        Ok(Expr::Tuple(items))
    }

    fn at_close(&self) -> bool {
        self.peek().is_none() || self.is_op(")") || self.is_op("]") || self.is_op("}")
    }

    /// Conditional expression: `a if c else b`.
    fn expr(&mut self) -> Result<Expr, EvalError> {
        self.enter()?;
        if self.is_kw("lambda") {
            return Err(EvalError::Syntax(
                "lambda expressions are not supported".into(),
            ));
        }
        let then = self.or_expr()?;
        let result = if self.eat_kw("if") {
            let cond = self.or_expr()?;
            if !self.eat_kw("else") {
                return Err(EvalError::Syntax(
                    "expected 'else' in conditional expression".into(),
                ));
            }
            let other = self.expr()?;
            Expr::IfElse {
                cond: Box::new(cond),
                then: Box::new(then),
                other: Box::new(other),
            }
        } else {
            then
        };
        self.depth -= 1;
        Ok(result)
    }

    fn or_expr(&mut self) -> Result<Expr, EvalError> {
        let mut left = self.and_expr()?;
        let mut chain = 0;
        while self.eat_kw("or") {
            self.enter()?;
            chain += 1;
            left = Expr::Or(Box::new(left), Box::new(self.and_expr()?));
        }
        self.depth -= chain;
        Ok(left)
    }

    fn and_expr(&mut self) -> Result<Expr, EvalError> {
        let mut left = self.not_expr()?;
        let mut chain = 0;
        while self.eat_kw("and") {
            self.enter()?;
            chain += 1;
            left = Expr::And(Box::new(left), Box::new(self.not_expr()?));
        }
        self.depth -= chain;
        Ok(left)
    }

    fn not_expr(&mut self) -> Result<Expr, EvalError> {
        if self.eat_kw("not") {
            self.enter()?;
            let inner = self.not_expr()?;
            self.depth -= 1;
            return Ok(Expr::Unary(UnOp::Not, Box::new(inner)));
        }
        self.comparison()
    }

    fn cmp_op(&mut self) -> Option<CmpOp> {
        let op = match self.peek()? {
            Tok::Op("==") => CmpOp::Eq,
            Tok::Op("!=") => CmpOp::Ne,
            Tok::Op("<") => CmpOp::Lt,
            Tok::Op("<=") => CmpOp::Le,
            Tok::Op(">") => CmpOp::Gt,
            Tok::Op(">=") => CmpOp::Ge,
            Tok::Name(n) if n == "in" => CmpOp::In,
            Tok::Name(n) if n == "is" => {
                let not = matches!(self.toks.get(self.pos + 1), Some(Tok::Name(m)) if m == "not");
                self.pos += usize::from(not);
                if not { CmpOp::IsNot } else { CmpOp::Is }
            }
            Tok::Name(n) if n == "not" => {
                if matches!(self.toks.get(self.pos + 1), Some(Tok::Name(m)) if m == "in") {
                    self.pos += 1;
                    CmpOp::NotIn
                } else {
                    return None;
                }
            }
            _ => return None,
        };
        self.pos += 1;
        Some(op)
    }

    fn comparison(&mut self) -> Result<Expr, EvalError> {
        let left = self.binary(0)?;
        let mut rest = Vec::new();
        while let Some(op) = self.cmp_op() {
            self.enter()?;
            rest.push((op, self.binary(0)?));
        }
        self.depth -= rest.len();
        Ok(if rest.is_empty() {
            left
        } else {
            Expr::Compare(Box::new(left), rest)
        })
    }

    /// Binary operators by precedence level, lowest first.
    fn binary(&mut self, level: usize) -> Result<Expr, EvalError> {
        const LEVELS: [&[(&str, BinOp)]; 6] = [
            &[("|", BinOp::BitOr)],
            &[("^", BinOp::BitXor)],
            &[("&", BinOp::BitAnd)],
            &[("<<", BinOp::Shl), (">>", BinOp::Shr)],
            &[("+", BinOp::Add), ("-", BinOp::Sub)],
            &[
                ("*", BinOp::Mul),
                ("/", BinOp::Div),
                ("//", BinOp::FloorDiv),
                ("%", BinOp::Mod),
            ],
        ];
        let Some(ops) = LEVELS.get(level) else {
            return self.unary();
        };
        let mut left = self.binary(level + 1)?;
        let mut chain = 0;
        'outer: loop {
            for (sym, op) in ops.iter() {
                if self.eat_op(sym) {
                    self.enter()?;
                    chain += 1;
                    let right = self.binary(level + 1)?;
                    left = Expr::Binary(*op, Box::new(left), Box::new(right));
                    continue 'outer;
                }
            }
            self.depth -= chain;
            return Ok(left);
        }
    }

    fn unary(&mut self) -> Result<Expr, EvalError> {
        let op = if self.eat_op("-") {
            UnOp::Neg
        } else if self.eat_op("+") {
            UnOp::Pos
        } else if self.eat_op("~") {
            UnOp::Invert
        } else {
            return self.power();
        };
        self.enter()?;
        let inner = self.unary()?;
        self.depth -= 1;
        Ok(Expr::Unary(op, Box::new(inner)))
    }

    fn power(&mut self) -> Result<Expr, EvalError> {
        let base = self.postfix()?;
        if self.eat_op("**") {
            self.enter()?;
            let exp = self.unary()?;
            self.depth -= 1;
            return Ok(Expr::Binary(BinOp::Pow, Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }

    fn postfix(&mut self) -> Result<Expr, EvalError> {
        let mut e = self.atom()?;
        let mut chain = 0;
        loop {
            self.enter()?;
            chain += 1;
            if self.eat_op(".") {
                match self.peek().cloned() {
                    Some(Tok::Name(n)) => {
                        self.pos += 1;
                        e = Expr::Attr(Box::new(e), n);
                    }
                    _ => {
                        return Err(EvalError::Syntax(
                            "expected attribute name after '.'".into(),
                        ));
                    }
                }
            } else if self.eat_op("(") {
                e = self.call_args(e)?;
            } else if self.eat_op("[") {
                e = self.subscript(e)?;
            } else {
                self.depth -= chain;
                return Ok(e);
            }
        }
    }

    fn call_args(&mut self, func: Expr) -> Result<Expr, EvalError> {
        self.enter()?;
        let mut args = Vec::new();
        let mut kwargs = Vec::new();
        while !self.is_op(")") {
            if self.is_op("*") || self.is_op("**") {
                return Err(EvalError::Syntax(
                    "argument unpacking is not supported".into(),
                ));
            }
            let keyword = match (self.peek(), self.toks.get(self.pos + 1)) {
                (Some(Tok::Name(name)), Some(Tok::Op("="))) => Some(name.clone()),
                _ => None,
            };
            if let Some(name) = keyword {
                self.pos += 2;
                kwargs.push((name, self.expr()?));
            } else {
                if !kwargs.is_empty() {
                    return Err(EvalError::Syntax(
                        "positional argument follows keyword argument".into(),
                    ));
                }
                args.push(self.expr()?);
            }
            if self.is_kw("for") {
                return Err(EvalError::Syntax("comprehensions are not supported".into()));
            }
            if !self.eat_op(",") {
                break;
            }
        }
        self.expect_op(")")?;
        self.depth -= 1;
        Ok(Expr::Call(Box::new(func), args, kwargs))
    }

    fn subscript(&mut self, target: Expr) -> Result<Expr, EvalError> {
        self.enter()?;
        let mut parts: [Option<Box<Expr>>; 3] = [None, None, None];
        let mut idx = 0;
        let mut is_slice = false;
        loop {
            if self.is_op(":") {
                self.pos += 1;
                is_slice = true;
                idx += 1;
                if idx > 2 {
                    return Err(EvalError::Syntax("invalid slice".into()));
                }
                continue;
            }
            if self.is_op("]") {
                break;
            }
            if parts[idx].is_some() {
                return Err(EvalError::Syntax("invalid subscript".into()));
            }
            parts[idx] = Some(Box::new(if is_slice {
                self.expr()?
            } else {
                self.tuple_or_expr()?
            }));
        }
        self.expect_op("]")?;
        self.depth -= 1;
        if is_slice {
            return Ok(Expr::Slice(Box::new(target), parts));
        }
        match parts[0].take() {
            Some(index) => Ok(Expr::Index(Box::new(target), index)),
            None => Err(EvalError::Syntax("empty subscript".into())),
        }
    }

    fn atom(&mut self) -> Result<Expr, EvalError> {
        let Some(tok) = self.peek().cloned() else {
            return Err(EvalError::Syntax("unexpected end of expression".into()));
        };
        self.pos += 1;
        match tok {
            Tok::Int(i) => Ok(Expr::Int(i)),
            Tok::Float(f) => Ok(Expr::Float(f)),
            Tok::Str(mut s) => {
                while let Some(Tok::Str(more)) = self.peek() {
                    s.push_str(more);
                    self.pos += 1;
                }
                Ok(Expr::Str(s))
            }
            Tok::Name(n) => match n.as_str() {
                "None" => Ok(Expr::None),
                "True" => Ok(Expr::Bool(true)),
                "False" => Ok(Expr::Bool(false)),
                "and" | "or" | "not" | "if" | "else" | "in" | "is" | "for" | "lambda"
                | "import" | "def" | "class" | "return" | "yield" | "await" | "del" | "pass"
                | "while" => Err(EvalError::Syntax(format!("unexpected keyword '{n}'"))),
                _ => Ok(Expr::Name(n)),
            },
            Tok::Op("(") => {
                self.enter()?;
                if self.eat_op(")") {
                    self.depth -= 1;
                    return Ok(Expr::Tuple(Vec::new()));
                }
                let first = self.expr()?;
                let e = if self.is_op(",") {
                    let mut items = vec![first];
                    while self.eat_op(",") && !self.is_op(")") {
                        items.push(self.expr()?);
                    }
                    Expr::Tuple(items)
                } else {
                    first
                };
                self.check_no_comprehension()?;
                self.expect_op(")")?;
                self.depth -= 1;
                Ok(e)
            }
            Tok::Op("[") => {
                self.enter()?;
                let items = self.sequence("]")?;
                self.depth -= 1;
                Ok(Expr::List(items))
            }
            Tok::Op("{") => {
                self.enter()?;
                let mut entries = Vec::new();
                while !self.is_op("}") {
                    let k = self.expr()?;
                    if !self.eat_op(":") {
                        return Err(EvalError::Syntax("set literals are not supported".into()));
                    }
                    entries.push((k, self.expr()?));
                    self.check_no_comprehension()?;
                    if !self.eat_op(",") {
                        break;
                    }
                }
                self.expect_op("}")?;
                self.depth -= 1;
                Ok(Expr::Dict(entries))
            }
            other => Err(EvalError::Syntax(format!(
                "unexpected {}",
                describe(&other)
            ))),
        }
    }

    fn check_no_comprehension(&self) -> Result<(), EvalError> {
        if self.is_kw("for") {
            Err(EvalError::Syntax("comprehensions are not supported".into()))
        } else {
            Ok(())
        }
    }

    fn sequence(&mut self, close: &str) -> Result<Vec<Expr>, EvalError> {
        let mut items = Vec::new();
        while !self.is_op(close) {
            items.push(self.expr()?);
            self.check_no_comprehension()?;
            if !self.eat_op(",") {
                break;
            }
        }
        self.expect_op(close)?;
        Ok(items)
    }
}
